#include "clients/kurmetctl/client_errors.hpp"

#include <nlohmann/json.hpp>

#include "server/status_details.hpp"

namespace kurmet::ctl {

RpcError DescribeStatus(const grpc::Status& status) {
  RpcError error;
  error.code = server::StatusCodeName(status.error_code());
  error.message = status.error_message();
  google::rpc::Status details;
  if (!status.error_details().empty() && details.ParseFromString(status.error_details())) {
    const server::ServiceError decoded = server::FromRpcStatus(details);
    error.reason = decoded.reason;
    error.metadata = decoded.metadata;
  }
  return error;
}

std::string FormatError(const RpcError& error) {
  std::string text = error.code;
  if (!error.reason.empty()) text += " (" + error.reason + ")";
  return text + ": " + error.message;
}

std::string ErrorJson(const RpcError& error) {
  nlohmann::json j;
  j["error"] = {{"code", error.code},
                {"reason", error.reason},
                {"message", error.message},
                {"metadata", error.metadata}};
  return j.dump(2);
}

}  // namespace kurmet::ctl
