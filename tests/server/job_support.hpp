// Client-side helpers of the tuner tests: a jump tuning request, a job's metadata and
// result, and waiting for a job to end.
#pragma once

#include <grpcpp/client_context.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "kurmet/v1/tuner_service.grpc.pb.h"
#include "tests/server/client_support.hpp"

namespace kurmet::testing {

inline v1::SubmitJobRequest JumpJobRequest(int evaluations, const std::string& algorithm,
                                           std::uint64_t seed = 1) {
  v1::SubmitJobRequest r;
  r.mutable_spec()->mutable_jump();
  r.mutable_spec()->set_algorithm(algorithm);
  r.mutable_spec()->set_max_evaluations(evaluations);
  r.mutable_spec()->set_seed(seed);
  return r;
}

inline v1::TuningMetadata MetadataOf(const google::longrunning::Operation& op) {
  v1::TuningMetadata m;
  EXPECT_TRUE(op.metadata().UnpackTo(&m)) << op.name();
  return m;
}

inline v1::TuningResult ResultOf(const google::longrunning::Operation& op) {
  v1::TuningResult r;
  EXPECT_TRUE(op.has_response() && op.response().UnpackTo(&r)) << op.DebugString();
  return r;
}

inline grpc::Status SubmitJob(v1::TunerService::Stub& stub, const v1::SubmitJobRequest& request,
                              google::longrunning::Operation& op) {
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  return stub.SubmitJob(&context, request, &op);
}

inline grpc::Status GetJob(v1::TunerService::Stub& stub, const std::string& name,
                           google::longrunning::Operation& op) {
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  v1::GetJobRequest request;
  request.set_name(name);
  return stub.GetJob(&context, request, &op);
}

/// Polls GetJob until pred(metadata) or the timeout; the last operation read.
template <class Pred>
google::longrunning::Operation PollJob(v1::TunerService::Stub& stub, const std::string& name,
                                       Pred pred,
                                       std::chrono::seconds timeout = std::chrono::seconds(300)) {
  google::longrunning::Operation op;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const grpc::Status s = GetJob(stub, name, op);
    if (!s.ok()) {
      ADD_FAILURE() << "GetJob: " << s.error_message();
      break;
    }
    if (pred(MetadataOf(op)) || op.done()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return op;
}

inline google::longrunning::Operation WaitJobDone(v1::TunerService::Stub& stub,
                                                  const std::string& name) {
  return PollJob(stub, name, [](const v1::TuningMetadata&) { return false; });
}

}  // namespace kurmet::testing
