#include "server/tuner_service.hpp"

#include <cmath>
#include <thread>

#include "server/request_log.hpp"
#include "server/status_details.hpp"
#include "server/tuner_proto.hpp"

namespace kurmet::server {
namespace {

constexpr std::size_t kMaxRequestIdLength = 128;
constexpr double kDefaultWaitS = 60;
constexpr double kDefaultWatchIntervalS = 0.2;
constexpr double kMaxWatchIntervalS = 60;
constexpr std::chrono::milliseconds kSlice{200};

constexpr std::size_t kMessageShown = 400;

constexpr int kDefaultEvaluationPage = 1000;
constexpr int kMaxEvaluationPage = 10000;

}  // namespace

grpc::Status ShuttingDownStatus(const tuner::JobSnapshot& job) {
  return ToGrpcStatus(ServiceError{grpc::StatusCode::UNAVAILABLE,
                                   reason::kServerShuttingDown,
                                   "the server is shutting down; the job resumes when it starts "
                                   "again",
                                   {{"operation", job.name}}});
}

std::optional<tuner::JobSnapshot> WaitForJob(const tuner::JobManager& jobs, long number,
                                             std::chrono::system_clock::time_point deadline,
                                             const grpc::ServerContext& context) {
  auto job = jobs.Get(number);
  while (job && !tuner::IsFinal(job->job.state) && !context.IsCancelled() && !jobs.stopping()) {
    const auto now = std::chrono::system_clock::now();
    if (now >= deadline) break;
    const auto slice = std::min<std::chrono::system_clock::duration>(deadline - now, kSlice);
    job = jobs.WaitForChange(number, job->version, std::chrono::steady_clock::now() + slice);
  }
  return job;
}

grpc::Status TunerServiceImpl::SubmitJob(grpc::ServerContext* context,
                                         const v1::SubmitJobRequest* request,
                                         google::longrunning::Operation* response) {
  RequestLog log("SubmitJob", context);
  if (auto refused = auth_.Refusal(*context, Access::kMotion)) return log.Done(*refused);
  if (request->request_id().size() > kMaxRequestIdLength) {
    return log.Done(ToGrpcStatus(InvalidField("request_id", reason::kFieldOutOfRange,
                                              std::to_string(request->request_id().size()) +
                                                  " characters; at most " +
                                                  std::to_string(kMaxRequestIdLength))));
  }
  try {
    const tuner::JobSpec spec = JobSpecFromProto(request->spec());
    *response = JobToOperation(jobs_.Submit(spec, request->request_id()));
  } catch (const tuner::InvalidJob& e) {
    return log.Done(ToGrpcStatus(
        InvalidField(RequestFieldOf(e, request->spec()), reason::kFieldOutOfRange, e.what())));
  } catch (const tuner::QueueFull& e) {
    return log.Done(ToGrpcStatus(
        ServiceError{grpc::StatusCode::RESOURCE_EXHAUSTED, reason::kQueueFull, e.what(), {}}));
  } catch (const tuner::ShuttingDown& e) {
    return log.Done(ToGrpcStatus(
        ServiceError{grpc::StatusCode::UNAVAILABLE, reason::kServerShuttingDown, e.what(), {}}));
  } catch (const std::exception& e) {  // the server's own inputs (its plant, its configs)
    return log.Done(ToGrpcStatus(ServiceError{grpc::StatusCode::FAILED_PRECONDITION,
                                              reason::kJobFailed,
                                              Shortened(e.what(), kMessageShown),
                                              {}}));
  }
  return log.Done(grpc::Status::OK, response->name());
}

grpc::Status TunerServiceImpl::GetJob(grpc::ServerContext* context,
                                      const v1::GetJobRequest* request,
                                      google::longrunning::Operation* response) {
  RequestLog log("GetJob", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  const auto number = tuner::JobManager::NumberOf(request->name());
  const auto job = number ? jobs_.Get(*number) : std::nullopt;
  if (!job) return log.Done(NotFoundStatus("job", request->name()));
  *response = JobToOperation(*job);
  return log.Done(grpc::Status::OK, job->name);
}

grpc::Status TunerServiceImpl::ListJobs(grpc::ServerContext* context,
                                        const v1::ListJobsRequest* request,
                                        v1::ListJobsResponse* response) {
  RequestLog log("ListJobs", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  if (!v1::JobState_IsValid(request->state())) {
    return log.Done(
        ToGrpcStatus(InvalidField("state", reason::kUnknownEnumValue,
                                  std::to_string(request->state()) + " is not a JobState")));
  }
  for (const tuner::JobSnapshot& job : jobs_.List()) {
    if (request->state() == v1::JOB_STATE_UNSPECIFIED ||
        JobStateToProto(job.job.state) == request->state()) {
      *response->add_jobs() = JobToOperation(job);
    }
  }
  return log.Done(grpc::Status::OK);
}

grpc::Status TunerServiceImpl::CancelJob(grpc::ServerContext* context,
                                         const v1::CancelJobRequest* request,
                                         google::longrunning::Operation* response) {
  RequestLog log("CancelJob", context);
  if (auto refused = auth_.Refusal(*context, Access::kMotion)) return log.Done(*refused);
  const auto number = tuner::JobManager::NumberOf(request->name());
  const auto job = number ? jobs_.Cancel(*number) : std::nullopt;
  if (!job) return log.Done(NotFoundStatus("job", request->name()));
  *response = JobToOperation(*job);
  return log.Done(grpc::Status::OK, job->name);
}

grpc::Status TunerServiceImpl::WaitJob(grpc::ServerContext* context,
                                       const v1::WaitJobRequest* request,
                                       google::longrunning::Operation* response) {
  RequestLog log("WaitJob", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  if (!(request->timeout_s() >= 0) || !std::isfinite(request->timeout_s())) {
    return log.Done(ToGrpcStatus(InvalidField("timeout_s", reason::kFieldOutOfRange,
                                              "must be a finite number >= 0 (0: 60 s)")));
  }
  const double timeout_s = request->timeout_s() == 0 ? kDefaultWaitS : request->timeout_s();
  const auto deadline =
      std::min(context->deadline(),
               std::chrono::system_clock::now() +
                   std::chrono::duration_cast<std::chrono::system_clock::duration>(
                       std::chrono::duration<double>(std::min(timeout_s, 24 * 3600.0))));
  const auto number = tuner::JobManager::NumberOf(request->name());
  const auto job = number ? WaitForJob(jobs_, *number, deadline, *context) : std::nullopt;
  if (!job) return log.Done(NotFoundStatus("job", request->name()));
  if (!tuner::IsFinal(job->job.state) && jobs_.stopping())
    return log.Done(ShuttingDownStatus(*job));
  *response = JobToOperation(*job);
  return log.Done(grpc::Status::OK, job->name + (response->done() ? " done" : " still running"));
}

grpc::Status TunerServiceImpl::WatchJob(
    grpc::ServerContext* context, const v1::WatchJobRequest* request,
    grpc::ServerWriter<google::longrunning::Operation>* writer) {
  RequestLog log("WatchJob", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  if (!(request->min_interval_s() >= 0 && request->min_interval_s() <= kMaxWatchIntervalS)) {
    return log.Done(ToGrpcStatus(InvalidField(
        "min_interval_s", reason::kFieldOutOfRange,
        "outside the allowed range [0, " + std::to_string(kMaxWatchIntervalS) + "] s (0: 0.2 s)")));
  }
  const auto interval =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(
          request->min_interval_s() == 0 ? kDefaultWatchIntervalS : request->min_interval_s()));
  const auto number = tuner::JobManager::NumberOf(request->name());
  auto job = number ? jobs_.Get(*number) : std::nullopt;
  if (!job) return log.Done(NotFoundStatus("job", request->name()));
  long sent = -1;
  for (;;) {
    if (job->version != sent) {
      if (!writer->Write(JobToOperation(*job))) {
        return log.Done(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      }
      sent = job->version;
      if (tuner::IsFinal(job->job.state)) return log.Done(grpc::Status::OK, job->name + " done");
      // At most one update per interval; the next one carries every change since.
      const auto next = std::chrono::steady_clock::now() + interval;
      while (std::chrono::steady_clock::now() < next && !context->IsCancelled()) {
        std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
            next - std::chrono::steady_clock::now(), kSlice));
      }
    }
    if (context->IsCancelled()) {
      return log.Done(grpc::Status(grpc::StatusCode::CANCELLED, "the client cancelled"));
    }
    if (jobs_.stopping()) return log.Done(ShuttingDownStatus(*job));
    job = jobs_.WaitForChange(*number, sent, std::chrono::steady_clock::now() + kSlice);
  }
}

grpc::Status TunerServiceImpl::ListEvaluations(grpc::ServerContext* context,
                                               const v1::ListEvaluationsRequest* request,
                                               v1::ListEvaluationsResponse* response) {
  RequestLog log("ListEvaluations", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  const auto number = tuner::JobManager::NumberOf(request->name());
  const auto job = number ? jobs_.Get(*number) : std::nullopt;
  if (!job) return log.Done(NotFoundStatus("job", request->name()));
  if (request->page_size() < 0 || request->page_size() > kMaxEvaluationPage) {
    return log.Done(ToGrpcStatus(
        InvalidField("page_size", reason::kFieldOutOfRange,
                     std::to_string(request->page_size()) + " is outside the allowed range [0, " +
                         std::to_string(kMaxEvaluationPage) +
                         "] (0: " + std::to_string(kDefaultEvaluationPage) + ")")));
  }
  int after = 0;
  if (!request->page_token().empty()) {
    try {
      after = std::stoi(request->page_token());
    } catch (const std::exception&) {
      after = -1;
    }
    if (after < 0) {
      return log.Done(ToGrpcStatus(
          InvalidField("page_token", reason::kFieldOutOfRange, "not a token this server issued")));
    }
  }
  const int page = request->page_size() == 0 ? kDefaultEvaluationPage : request->page_size();
  try {
    const tuner::JobProblem problem = tuner::MakeJobProblem(job->spec, jobs_.environment());
    for (const auto& n : problem.problem->parameter_names()) response->add_parameter_names(n);
    for (const auto& n : problem.problem->constraint_names()) response->add_constraint_names(n);
    for (const auto& n : problem.problem->metric_names()) response->add_metric_names(n);
  } catch (const std::exception&) {
    // The names are for display; a job whose inputs no longer load still has its table.
  }
  const std::vector<tuner::EvaluationRecord> rows = jobs_.Evaluations(*number, after, page);
  if (static_cast<int>(rows.size()) == page) {
    response->set_next_page_token(std::to_string(rows.back().index));
  }
  for (const tuner::EvaluationRecord& r : rows) {
    v1::EvaluationRow* row = response->add_evaluations();
    row->set_index(r.index);
    row->set_seed(r.seed);
    for (double x : r.x) row->add_x(x);
    row->set_ok(r.evaluation.ok);
    row->set_failure(r.evaluation.failure);
    row->set_objective(r.evaluation.objective);
    for (double c : r.evaluation.constraints) row->add_constraints(c);
    for (const auto& [name, value] : r.evaluation.metrics) {
      v1::NamedValue* v = row->add_metrics();
      v->set_name(name);
      v->set_value(value);
    }
    row->set_duration_s(r.duration_s);
  }
  return log.Done(grpc::Status::OK, job->name);
}

}  // namespace kurmet::server
