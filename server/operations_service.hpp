// google.longrunning.Operations over the OperationStore and the tuner's jobs: Get, List,
// Wait, Delete, and Cancel (which ends a running sequence like Stop: motors holding,
// operation CANCELLED; or cancels a job as TunerService.CancelJob does). Jobs
// ("operations/tune-<n>") are kept with their evaluations and are not deleted.
#pragma once

#include <google/longrunning/operations.grpc.pb.h>

#include "server/call_auth.hpp"
#include "server/operations.hpp"
#include "server/robot_owner.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::server {

class OperationsServiceImpl final : public google::longrunning::Operations::Service {
 public:
  /// auth: who may call what (server/call_auth.hpp).
  OperationsServiceImpl(OperationStore& operations, RobotOwner& owner, tuner::JobManager& jobs,
                        const CallAuth& auth)
      : operations_(operations), owner_(owner), jobs_(jobs), auth_(auth) {}

  grpc::Status ListOperations(grpc::ServerContext* context,
                              const google::longrunning::ListOperationsRequest* request,
                              google::longrunning::ListOperationsResponse* response) override;
  grpc::Status GetOperation(grpc::ServerContext* context,
                            const google::longrunning::GetOperationRequest* request,
                            google::longrunning::Operation* response) override;
  grpc::Status DeleteOperation(grpc::ServerContext* context,
                               const google::longrunning::DeleteOperationRequest* request,
                               google::protobuf::Empty* response) override;
  grpc::Status CancelOperation(grpc::ServerContext* context,
                               const google::longrunning::CancelOperationRequest* request,
                               google::protobuf::Empty* response) override;
  grpc::Status WaitOperation(grpc::ServerContext* context,
                             const google::longrunning::WaitOperationRequest* request,
                             google::longrunning::Operation* response) override;

 private:
  OperationStore& operations_;
  RobotOwner& owner_;
  tuner::JobManager& jobs_;
  const CallAuth& auth_;
};

}  // namespace kurmet::server
