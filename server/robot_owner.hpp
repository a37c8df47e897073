// The one owner of the robot: a control thread of its own runs the motion sequences, one at
// a time, through control::RunController, and is the only thread that ever touches the
// RobotBackend. RPC threads hand it sequences (Start), ask it to end them (Stop) and read
// its state (Status); none of those calls waits for a control tick, so status and telemetry
// stay responsive while a sequence runs.
//
// Every sequence ends with the motors holding (the runner's safe stop): when a stop is
// requested (Stop, the client cancelling its call, a deadline, server shutdown) the motors
// hold for hold_s, then the robot reports idle; when the robot faults it is commanded to
// hold at once and the fault is recorded.
#pragma once

#include <google/longrunning/operations.pb.h>
#include <google/protobuf/timestamp.pb.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "kurmet/v1/robot_service.pb.h"
#include "server/operations.hpp"
#include "server/robot_backend.hpp"
#include "server/sequence_job.hpp"
#include "server/status_details.hpp"
#include "server/telemetry_hub.hpp"

namespace kurmet::server {

/// Why a sequence is being ended before its end.
enum class StopReason {
  kNone,
  kStopRequest,       // Stop or CancelOperation
  kClientCancelled,   // the client cancelled the call that started it
  kDeadlineExceeded,  // that call's deadline passed
  kShutdown,          // SIGINT / SIGTERM
  kEmergencyStop,     // Stop with emergency: the motors turned off
};

struct RobotOwnerOptions {
  bool realtime = false;  // pace the ticks to the wall clock
  double hold_s = 0.1;    // how long the motors are commanded to hold after a stop
  /// The control thread's SCHED_FIFO priority (1-99; 0: the default scheduling). A robot
  /// paced by its own clock (the Galil) must be fed on time whatever else the host runs.
  int realtime_priority = 0;
};

class RobotOwner {
 public:
  RobotOwner(std::unique_ptr<RobotBackend> backend, TelemetryHub& hub, OperationStore& operations,
             RobotOwnerOptions options);
  /// Shuts down (stops the running sequence safely) and joins the control thread.
  ~RobotOwner();
  RobotOwner(const RobotOwner&) = delete;
  RobotOwner& operator=(const RobotOwner&) = delete;

  /// Queues the sequence and records its Operation (done = false), which it returns: the
  /// Operation as accepted, whatever the control thread does with it next. ABORTED /
  /// ROBOT_BUSY if a sequence runs or is queued; UNAVAILABLE / SERVER_SHUTTING_DOWN after
  /// Shutdown().
  std::variant<google::longrunning::Operation, ServiceError> Start(
      std::shared_ptr<SequenceJob> job);

  /// Asks the running sequence to end (only if its operation is `operation`, when given).
  /// Returns the operation being stopped, or nullopt if nothing (matching) runs.
  std::optional<std::string> Stop(StopReason reason, const std::string& operation = {});
  /// An emergency stop: the running or queued sequence ends (kEmergencyStop) and the control
  /// thread turns the motors off at its next tick, at once when nothing runs, or before a
  /// queued sequence would start (which then ends EMERGENCY_STOP without moving); a Galil
  /// being prepared abandons it. Returns the operation stopped, if any, and the request's
  /// number for WaitMotorsOff.
  struct EmergencyStopRequest {
    std::optional<std::string> stopped;
    std::uint64_t request = 0;
  };
  EmergencyStopRequest EmergencyStop();
  /// Waits until the control thread has acted on the request: whether the motors are off
  /// (false for a robot without amplifiers to disable), nullopt at the deadline.
  std::optional<bool> WaitMotorsOff(std::uint64_t request,
                                    std::chrono::system_clock::time_point deadline);
  /// Waits until no sequence runs (or the deadline). True if idle.
  bool WaitIdle(std::chrono::system_clock::time_point deadline);

  v1::RobotStatus Status() const;
  /// Stops the running sequence with kShutdown, refuses new ones and joins the thread.
  void Shutdown();

  // Immutable facts about the backend, readable from any thread.
  const std::string& backend_name() const { return backend_name_; }
  double control_period_s() const { return control_period_s_; }
  bool has_ground_truth() const { return has_ground_truth_; }
  const std::string& integrator() const { return integrator_; }
  /// The host's model of the robot, for checking specs (immutable).
  const plant::PlantModel& model() const { return model_; }

 private:
  void ControlLoop();
  void RunSequence(const std::shared_ptr<SequenceJob>& job);
  ServiceError StopError(StopReason reason, const std::string& operation) const;
  void SetState(v1::MotionState state);
  /// On the control thread: turns the motors off if an emergency stop asked. True if so.
  bool TurnMotorsOffIfRequested();

  std::unique_ptr<RobotBackend> backend_;
  TelemetryHub& hub_;
  OperationStore& operations_;
  const RobotOwnerOptions options_;
  const std::string backend_name_;
  const double control_period_s_;
  const bool has_ground_truth_;
  const std::string integrator_;
  const plant::PlantModel& model_;

  // Lock order: mutex_, then the OperationStore's (Start and the end of a sequence write the
  // record under mutex_, so that "Operation done" and "robot idle" are one step).
  mutable std::mutex mutex_;
  std::condition_variable wake_;  // a sequence was queued, or shutdown
  std::condition_variable idle_;  // the robot became idle
  std::shared_ptr<SequenceJob> pending_;
  std::shared_ptr<SequenceJob> running_;
  v1::MotionState state_ = v1::MOTION_STATE_IDLE;
  google::protobuf::Timestamp start_time_;
  std::optional<v1::Fault> last_fault_;
  bool shutdown_ = false;
  bool motors_off_requested_ = false;      // EmergencyStop(), until the control thread acts
  std::uint64_t motors_off_requests_ = 0;  // emergency stops asked
  std::uint64_t motors_off_served_ = 0;    // of them, acted on by the control thread
  bool motors_off_ = false;                // what the last one achieved

  std::atomic<StopReason> stop_reason_{StopReason::kNone};
  std::atomic<double> sequence_t_s_{0.0};
  long tick_ = 0;  // control ticks since start (control thread only)

  std::thread thread_;
};

/// The current wall-clock time as a protobuf Timestamp.
google::protobuf::Timestamp NowTimestamp();

}  // namespace kurmet::server
