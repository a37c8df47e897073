// How kurmetctl reports an error from the server: the canonical code, the ErrorInfo reason
// and the server's message, on stderr (and as JSON on stdout with --json).
#pragma once

#include <grpcpp/support/status.h>

#include <map>
#include <string>

namespace kurmet::ctl {

struct RpcError {
  std::string code;    // "INVALID_ARGUMENT", ...
  std::string reason;  // ErrorInfo.reason; empty if the status carried none
  std::string message;
  std::map<std::string, std::string> metadata;
};

RpcError DescribeStatus(const grpc::Status& status);
/// "CODE (REASON): message"
std::string FormatError(const RpcError& error);
/// {"error": {"code":..., "reason":..., "message":..., "metadata":{...}}}
std::string ErrorJson(const RpcError& error);

}  // namespace kurmet::ctl
