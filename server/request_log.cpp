#include "server/request_log.hpp"

#include <spdlog/spdlog.h>

#include "server/status_details.hpp"

namespace kurmet::server {

RequestLog::RequestLog(const char* method, const grpc::ServerContext* context)
    : method_(method), peer_(context->peer()), start_(std::chrono::steady_clock::now()) {}

grpc::Status RequestLog::Done(const grpc::Status& status, const std::string& note) {
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  std::string reason;
  if (!status.ok() && !status.error_details().empty()) {
    google::rpc::Status details;
    if (details.ParseFromString(status.error_details())) reason = FromRpcStatus(details).reason;
  }
  if (status.ok()) {
    spdlog::info("rpc {} from {}: OK in {:.1f} ms{}{}", method_, peer_, ms,
                 note.empty() ? "" : "; ", note);
  } else {
    spdlog::info("rpc {} from {}: {} {} in {:.1f} ms: {}", method_, peer_,
                 StatusCodeName(status.error_code()), reason, ms, status.error_message());
  }
  return status;
}

}  // namespace kurmet::server
