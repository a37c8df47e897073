// Client-side helpers of the service tests: calls with deadlines, the ErrorInfo of a
// status, a sequence call collected whole, a telemetry recorder, and the same drop run
// in-process through the runner for reference.
#pragma once

#include <google/longrunning/operations.grpc.pb.h>
#include <grpcpp/client_context.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "control/drop.hpp"
#include "control/simulated_run.hpp"
#include "kurmet/v1/robot_service.grpc.pb.h"

namespace kurmet::testing {

/// Generous deadlines: the suite also runs under ASan on a loaded 2-core machine.
inline constexpr std::chrono::seconds kCallDeadline{30};

struct ErrorInfoView {
  std::string reason;
  std::string domain;
  std::map<std::string, std::string> metadata;
  int details = 0;  // how many ErrorInfo details the status carried
};
ErrorInfoView ErrorInfoOf(const grpc::Status& status);
ErrorInfoView ErrorInfoOf(const google::rpc::Status& status);

void SetDeadline(grpc::ClientContext& context, std::chrono::milliseconds from_now);

/// Everything one RunSequence call produced, in order.
struct SequenceCall {
  grpc::Status status;
  std::vector<v1::SequenceUpdate> updates;
  std::string operation;  // from the first update
  std::vector<v1::HopEvent> events;
  std::vector<v1::TelemetrySample> samples;
  bool has_result = false;
  v1::SequenceResult result;
};
/// Runs the call to its end. context may be given to cancel it from another thread.
SequenceCall CallSequence(v1::RobotService::Stub& stub, const v1::RunSequenceRequest& request,
                          grpc::ClientContext* context = nullptr);

/// A drop request with the spec's fields set (all of them: the defaults are the spec's).
v1::RunSequenceRequest DropRequest(const control::DropSpec& spec = {});
/// A drop request with only its duration set (the server's defaults for the rest).
v1::RunSequenceRequest DropRequest(double duration_s);

v1::RobotStatus GetStatus(v1::RobotService::Stub& stub);
/// Polls GetStatus until a sequence runs at t >= min_t_s (false after timeout).
bool WaitUntilRunning(v1::RobotService::Stub& stub, double min_t_s,
                      std::chrono::seconds timeout = std::chrono::seconds(30));

/// StreamTelemetry at rate_hz on a thread of its own until Stop().
class TelemetryRecorder {
 public:
  TelemetryRecorder(v1::RobotService::Stub& stub, double rate_hz,
                    v1::TelemetrySource source = v1::TELEMETRY_SOURCE_GROUND_TRUTH);
  ~TelemetryRecorder();
  /// Cancels the stream (unless it already ended) and joins; returns its final status.
  grpc::Status Stop();
  /// Waits until the stream ends on its own (server shutdown) or the timeout.
  bool WaitEnded(std::chrono::seconds timeout);
  std::vector<v1::TelemetrySample> samples() const;

 private:
  grpc::ClientContext context_;
  mutable std::mutex mutex_;
  std::vector<v1::TelemetrySample> samples_;
  grpc::Status status_;
  std::atomic<bool> ended_{false};
  std::thread thread_;
};

/// The same drop run in this process through the one runner (default integrator and plant):
/// what the service must deliver.
struct ReferenceDropRun {
  control::SimulatedRun run;
  double settled_torso_height_m = 0;  // the controller's result
};
ReferenceDropRun ReferenceDrop(const control::DropSpec& spec,
                               std::vector<plant::PlantSample>* samples = nullptr);

}  // namespace kurmet::testing
