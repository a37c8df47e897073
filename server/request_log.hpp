// One log line per request: method, peer, outcome (code and ErrorInfo reason), duration.
#pragma once

#include <grpcpp/server_context.h>

#include <chrono>
#include <string>

namespace kurmet::server {

class RequestLog {
 public:
  RequestLog(const char* method, const grpc::ServerContext* context);
  /// Logs the line and passes the status through: `return log.Done(status);`.
  grpc::Status Done(const grpc::Status& status, const std::string& note = {});

 private:
  const char* method_;
  std::string peer_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace kurmet::server
