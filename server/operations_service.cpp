#include "server/operations_service.hpp"

#include <google/protobuf/duration.pb.h>

#include "server/request_log.hpp"
#include "server/status_details.hpp"
#include "server/tuner_proto.hpp"
#include "server/tuner_service.hpp"

namespace kurmet::server {
namespace {

constexpr int kMaxPageSize = 1000;
// WaitOperation without a timeout or a deadline waits at most this long (then returns the
// operation as it is; AIP-151 callers loop).
constexpr std::chrono::seconds kDefaultWait{60};
// A longer timeout waits this long (as WaitJob): a Duration may say 10000 years, which the
// clock's nanoseconds cannot add.
constexpr std::chrono::hours kMaxWait{24};

// The request's timeout in [0, kMaxWait].
std::chrono::milliseconds BoundedTimeout(const google::protobuf::Duration& timeout) {
  if (timeout.seconds() < 0 || (timeout.seconds() == 0 && timeout.nanos() <= 0)) {
    return std::chrono::milliseconds(0);
  }
  if (timeout.seconds() >= std::chrono::duration_cast<std::chrono::seconds>(kMaxWait).count()) {
    return kMaxWait;
  }
  return std::chrono::milliseconds(timeout.seconds() * 1000 + timeout.nanos() / 1'000'000);
}

grpc::Status NotFound(const std::string& name) {
  return NotFoundStatus("operation", name);
}

}  // namespace

grpc::Status OperationsServiceImpl::ListOperations(
    grpc::ServerContext* context, const google::longrunning::ListOperationsRequest* request,
    google::longrunning::ListOperationsResponse* response) {
  RequestLog log("ListOperations", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  if (!request->filter().empty()) {
    return log.Done(ToGrpcStatus(InvalidField("filter", reason::kFieldOutOfRange,
                                              "filters are not supported; leave it empty")));
  }
  if (request->page_size() < 0) {
    return log.Done(ToGrpcStatus(InvalidField("page_size", reason::kFieldOutOfRange,
                                              std::to_string(request->page_size()) +
                                                  " is outside the allowed range [0, " +
                                                  std::to_string(kMaxPageSize) + "]")));
  }
  auto all = operations_.List();
  for (const tuner::JobSnapshot& job : jobs_.List()) all.push_back(JobToOperation(job));
  std::size_t first = 0;
  if (!request->page_token().empty()) {
    try {
      first = std::stoul(request->page_token());
    } catch (const std::exception&) {
      return log.Done(ToGrpcStatus(
          InvalidField("page_token", reason::kFieldOutOfRange, "not a token this server issued")));
    }
  }
  const std::size_t page =
      request->page_size() == 0 ? kMaxPageSize : std::min(request->page_size(), kMaxPageSize);
  std::size_t i = first;
  for (; i < all.size() && i < first + page; ++i) *response->add_operations() = all[i];
  if (i < all.size()) response->set_next_page_token(std::to_string(i));
  return log.Done(grpc::Status::OK);
}

grpc::Status OperationsServiceImpl::GetOperation(
    grpc::ServerContext* context, const google::longrunning::GetOperationRequest* request,
    google::longrunning::Operation* response) {
  RequestLog log("GetOperation", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  if (const auto number = tuner::JobManager::NumberOf(request->name())) {
    const auto job = jobs_.Get(*number);
    if (!job) return log.Done(NotFound(request->name()));
    *response = JobToOperation(*job);
    return log.Done(grpc::Status::OK, job->name);
  }
  auto operation = operations_.Get(request->name());
  if (!operation) return log.Done(NotFound(request->name()));
  *response = *operation;
  return log.Done(grpc::Status::OK, request->name());
}

grpc::Status OperationsServiceImpl::DeleteOperation(
    grpc::ServerContext* context, const google::longrunning::DeleteOperationRequest* request,
    google::protobuf::Empty* /*response*/) {
  RequestLog log("DeleteOperation", context);
  if (auto refused = auth_.Refusal(*context, Access::kMotion)) return log.Done(*refused);
  if (const auto number = tuner::JobManager::NumberOf(request->name())) {
    if (!jobs_.Get(*number)) return log.Done(NotFound(request->name()));
    const std::string shown = ShortName(request->name());
    return log.Done(
        ToGrpcStatus(ServiceError{grpc::StatusCode::FAILED_PRECONDITION,
                                  reason::kOperationRunning,
                                  shown + " is a tuner job: jobs are kept with their evaluations",
                                  {{"operation", shown}}}));
  }
  auto operation = operations_.Get(request->name());
  if (!operation) return log.Done(NotFound(request->name()));
  if (!operation->done()) {
    const std::string shown = ShortName(request->name());
    return log.Done(ToGrpcStatus(ServiceError{grpc::StatusCode::FAILED_PRECONDITION,
                                              reason::kOperationRunning,
                                              shown + " is still running; cancel it first",
                                              {{"operation", shown}}}));
  }
  operations_.Delete(request->name());
  return log.Done(grpc::Status::OK, request->name());
}

grpc::Status OperationsServiceImpl::CancelOperation(
    grpc::ServerContext* context, const google::longrunning::CancelOperationRequest* request,
    google::protobuf::Empty* /*response*/) {
  RequestLog log("CancelOperation", context);
  if (auto refused = auth_.Refusal(*context, Access::kMotion)) return log.Done(*refused);
  if (const auto number = tuner::JobManager::NumberOf(request->name())) {
    const auto job = jobs_.Cancel(*number);
    if (!job) return log.Done(NotFound(request->name()));
    return log.Done(grpc::Status::OK, "cancelling " + job->name);
  }
  auto operation = operations_.Get(request->name());
  if (!operation) return log.Done(NotFound(request->name()));
  // Best effort (AIP-151): a done operation stays as it is; a running one ends CANCELLED.
  const bool stopping =
      !operation->done() && owner_.Stop(StopReason::kStopRequest, request->name()).has_value();
  return log.Done(grpc::Status::OK, stopping ? "cancelling " + request->name() : "already done");
}

grpc::Status OperationsServiceImpl::WaitOperation(
    grpc::ServerContext* context, const google::longrunning::WaitOperationRequest* request,
    google::longrunning::Operation* response) {
  RequestLog log("WaitOperation", context);
  if (auto refused = auth_.Refusal(*context, Access::kReadOnly)) return log.Done(*refused);
  auto now = std::chrono::system_clock::now();
  auto deadline = std::min(context->deadline(), now + kDefaultWait);
  if (request->has_timeout()) {
    deadline = std::min(context->deadline(), now + BoundedTimeout(request->timeout()));
  }
  if (const auto number = tuner::JobManager::NumberOf(request->name())) {
    const auto job = WaitForJob(jobs_, *number, deadline, *context);
    if (!job) return log.Done(NotFound(request->name()));
    if (!tuner::IsFinal(job->job.state) && jobs_.stopping()) {
      return log.Done(ShuttingDownStatus(*job));
    }
    *response = JobToOperation(*job);
    return log.Done(grpc::Status::OK, job->name + (response->done() ? " done" : " still running"));
  }
  std::optional<google::longrunning::Operation> operation;
  // In slices, so that a cancelled call does not hold its thread to the end.
  do {
    now = std::chrono::system_clock::now();
    operation =
        operations_.Wait(request->name(), std::min(deadline, now + std::chrono::milliseconds(200)));
    if (!operation) return log.Done(NotFound(request->name()));
  } while (!operation->done() && std::chrono::system_clock::now() < deadline &&
           !context->IsCancelled());
  *response = *operation;
  return log.Done(grpc::Status::OK,
                  request->name() + (operation->done() ? " done" : " still running"));
}

}  // namespace kurmet::server
