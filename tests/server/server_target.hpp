// A kurmet server for the service tests to talk to, behind one interface so that the same
// test bodies (service_contract_test.cpp) run against a real kurmetd over TCP (loopback
// binary) and against the services in-process (in-process binary).
#pragma once

#include <grpcpp/channel.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tests/temporary_directory.hpp"

namespace kurmet::testing {

struct TargetOptions {
  bool realtime = false;
  std::filesystem::path data_dir;       // empty: a fresh temporary directory
  std::vector<std::string> extra_args;  // more kurmetd options (loopback only)
};

class ServerTarget {
 public:
  virtual ~ServerTarget() = default;
  virtual std::shared_ptr<grpc::Channel> channel() = 0;
  /// "loopback" or "in-process".
  virtual std::string kind() const = 0;
  virtual const std::filesystem::path& data_dir() const = 0;
};

/// Defined once per test binary: a kurmetd process, or a ServerRuntime.
std::unique_ptr<ServerTarget> StartTarget(const TargetOptions& options);

}  // namespace kurmet::testing
