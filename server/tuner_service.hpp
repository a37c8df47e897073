// kurmet.v1 TunerService over the tuner's JobManager: the RPC threads only queue, read and
// cancel jobs; the jobs run on the manager's own threads.
#pragma once

#include "kurmet/v1/tuner_service.grpc.pb.h"
#include "server/call_auth.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::server {

class TunerServiceImpl final : public v1::TunerService::Service {
 public:
  /// auth: who may call what (server/call_auth.hpp).
  TunerServiceImpl(tuner::JobManager& jobs, const CallAuth& auth) : jobs_(jobs), auth_(auth) {}

  grpc::Status SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                         google::longrunning::Operation* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                      google::longrunning::Operation* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         google::longrunning::Operation* response) override;
  grpc::Status WaitJob(grpc::ServerContext* context, const v1::WaitJobRequest* request,
                       google::longrunning::Operation* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<google::longrunning::Operation>* writer) override;
  grpc::Status ListEvaluations(grpc::ServerContext* context,
                               const v1::ListEvaluationsRequest* request,
                               v1::ListEvaluationsResponse* response) override;

 private:
  tuner::JobManager& jobs_;
  const CallAuth& auth_;
};

/// UNAVAILABLE / SERVER_SHUTTING_DOWN for a call about a job that was not done when the
/// server began to shut down.
grpc::Status ShuttingDownStatus(const tuner::JobSnapshot& job);

/// Waits for the job in slices until it is done, the deadline passes, the call is
/// cancelled or the server shuts down; nullopt if there is no such job. Shared by WaitJob
/// and Operations.
std::optional<tuner::JobSnapshot> WaitForJob(const tuner::JobManager& jobs, long number,
                                             std::chrono::system_clock::time_point deadline,
                                             const grpc::ServerContext& context);

}  // namespace kurmet::server
