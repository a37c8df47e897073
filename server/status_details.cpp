#include "server/status_details.hpp"

#include "google/rpc/error_info.pb.h"

namespace kurmet::server {

google::rpc::Status ToRpcStatus(const ServiceError& error) {
  google::rpc::Status status;
  status.set_code(static_cast<int>(error.code));
  status.set_message(BoundedText(error.message, kMessageLimit));
  google::rpc::ErrorInfo info;
  info.set_reason(error.reason);
  info.set_domain(kErrorDomain);
  for (const auto& [key, value] : error.metadata) {
    (*info.mutable_metadata())[key] = BoundedText(value, kMetadataLimit);
  }
  status.add_details()->PackFrom(info);
  return status;
}

grpc::Status ToGrpcStatus(const ServiceError& error) {
  const google::rpc::Status status = ToRpcStatus(error);
  return grpc::Status(error.code, status.message(), status.SerializeAsString());
}

ServiceError FromRpcStatus(const google::rpc::Status& status) {
  ServiceError error;
  error.code = static_cast<grpc::StatusCode>(status.code());
  error.message = status.message();
  for (const auto& detail : status.details()) {
    google::rpc::ErrorInfo info;
    if (detail.UnpackTo(&info)) {
      error.reason = info.reason();
      error.metadata.insert(info.metadata().begin(), info.metadata().end());
      break;
    }
  }
  return error;
}

std::optional<ServiceError> InvalidArgumentFromProblems(const std::vector<std::string>& problems) {
  if (problems.empty()) return std::nullopt;
  ServiceError error{grpc::StatusCode::INVALID_ARGUMENT, reason::kFieldOutOfRange, "", {}};
  std::string fields;
  std::size_t shown = 0;
  for (const std::string& whole : problems) {
    // A request with a million bad list elements makes a million problems: the message
    // names those that fit and counts the others.
    if (error.message.size() >= kMessageLimit || fields.size() >= kMetadataLimit) break;
    ++shown;
    const std::string problem = BoundedText(whole, kProblemShown);
    if (!error.message.empty()) error.message += "; ";
    error.message += problem;
    // Every problem starts with the name of its field ("torso_height_m: ...").
    const std::string field = ShortName(problem.substr(0, problem.find(':')));
    if (!fields.empty()) fields += ",";
    fields += field;
    if (!error.metadata.count("field")) {
      error.metadata["field"] = field;
      error.metadata["problem"] = problem;
    }
  }
  if (shown < problems.size()) {
    error.message += "; and " + std::to_string(problems.size() - shown) + " more problems";
    fields += ",...";
  }
  error.metadata["fields"] = fields;
  return error;
}

ServiceError InvalidField(const std::string& field, const std::string& reason_code,
                          const std::string& message) {
  return ServiceError{grpc::StatusCode::INVALID_ARGUMENT,
                      reason_code,
                      field + ": " + message,
                      {{"field", field}, {"fields", field}, {"problem", field + ": " + message}}};
}

std::string Shortened(const std::string& text, std::size_t max_chars) {
  return BoundedText(text, max_chars);
}

grpc::Status NotFoundStatus(const std::string& what, const std::string& name) {
  const std::string shown = ShortName(name);
  return ToGrpcStatus(ServiceError{grpc::StatusCode::NOT_FOUND,
                                   reason::kOperationNotFound,
                                   "no " + what + " named '" + shown + "'",
                                   {{"operation", shown}}});
}

const char* StatusCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "?";
  }
}

}  // namespace kurmet::server
