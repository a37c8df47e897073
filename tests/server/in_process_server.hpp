// A fixture of the kind tests in kurmet_server_tests: a server with no TCP listener and a
// RobotService stub over its in-process channel (as kurmetctl --local), and the check of a
// refused spec.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "kurmet/v1/robot_service.grpc.pb.h"
#include "server/server_runtime.hpp"
#include "tests/server/client_support.hpp"

namespace kurmet::testing {

class InProcessServerTest : public ::testing::Test {
 protected:
  static server::ServerOptions Options() {
    server::ServerOptions options;
    options.listen_address.clear();
    return options;
  }
  /// The request is refused INVALID_ARGUMENT, with each of expected in the message, and no
  /// result.
  void ExpectRefused(const v1::RunSequenceRequest& request,
                     const std::vector<std::string>& expected) {
    const SequenceCall call = CallSequence(*robot_, request);
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << call.status.error_message();
    for (const std::string& text : expected) {
      EXPECT_NE(call.status.error_message().find(text), std::string::npos)
          << "'" << text << "' missing from: " << call.status.error_message();
    }
    EXPECT_FALSE(call.has_result);
  }

  server::ServerRuntime runtime_{Options()};
  std::unique_ptr<v1::RobotService::Stub> robot_ =
      v1::RobotService::NewStub(runtime_.InProcessChannel());
};

}  // namespace kurmet::testing
