#include "server/robot_owner.hpp"

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <cmath>

namespace kurmet::server {

google::protobuf::Timestamp NowTimestamp() {
  return google::protobuf::util::TimeUtil::GetCurrentTime();
}

// The SequenceContext of one run: sends the commands, paces them, takes telemetry for the
// hub and the sequence's own stream, and turns stop requests and robot faults into the end
// of the sequence. Control thread only.
class RobotOwner::Context final : public SequenceContext {
 public:
  Context(RobotOwner& owner, MotionSequence& sequence)
      : owner_(owner),
        sequence_(sequence),
        period_(std::chrono::duration<double>(owner.control_period_s_)),
        start_(std::chrono::steady_clock::now()) {}

  RobotBackend& backend() override { return *owner_.backend_; }

  void Sample() override {
    SampleNeeds needs = owner_.hub_.NeedsAt(owner_.tick_);
    const long decimation = sequence_.stream_decimation();
    const bool own = decimation > 0 && tick_ % decimation == 0;
    if (own) {
      needs.ground_truth |= sequence_.stream_needs().ground_truth;
      needs.sensors |= sequence_.stream_needs().sensors;
    }
    if (!needs.any()) return;
    auto sample = std::make_shared<RobotSample>();
    sample->t_s = static_cast<double>(tick_) * owner_.control_period_s_;
    sample->operation = sequence_.operation();
    sample->motors_holding = holding_;
    if (needs.ground_truth) sample->ground_truth = backend().GroundTruth();
    if (needs.sensors) sample->sensors = backend().Sensors();
    const SharedSample shared = std::move(sample);
    owner_.hub_.Publish(owner_.tick_, shared);
    if (own) sequence_.OfferSample(shared);
  }

  bool Tick(const plant::MotorCommand& command) override {
    if (owner_.stop_reason_.load() != StopReason::kNone) return false;
    const plant::RobotStatus status = backend().robot().Write(command);
    Advance();
    if (!status.ok) {
      fault_ = status.message;
      return false;
    }
    return owner_.stop_reason_.load() == StopReason::kNone;
  }

  void ReportTime(double t_s) override { owner_.sequence_t_s_.store(t_s); }

  /// One tick of the safe stop. False if the robot faulted.
  bool Hold() {
    holding_ = true;
    const plant::RobotStatus status = backend().robot().HoldMotors();
    Advance();
    if (!status.ok) fault_ = status.message;
    ReportTime(static_cast<double>(tick_) * owner_.control_period_s_);
    return status.ok;
  }

  void set_holding() { holding_ = true; }
  const std::optional<std::string>& fault() const { return fault_; }
  double t_s() const { return static_cast<double>(tick_) * owner_.control_period_s_; }

 private:
  void Advance() {
    ++tick_;
    ++owner_.tick_;
    if (owner_.options_.realtime) {
      std::this_thread::sleep_until(start_ +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        period_ * static_cast<double>(tick_)));
    }
  }

  RobotOwner& owner_;
  MotionSequence& sequence_;
  const std::chrono::duration<double> period_;
  const std::chrono::steady_clock::time_point start_;
  long tick_ = 0;  // ticks since the sequence started
  bool holding_ = false;
  std::optional<std::string> fault_;
};

RobotOwner::RobotOwner(std::unique_ptr<RobotBackend> backend, TelemetryHub& hub,
                       OperationStore& operations, RobotOwnerOptions options)
    : backend_(std::move(backend)),
      hub_(hub),
      operations_(operations),
      options_(options),
      backend_name_(backend_->name()),
      control_period_s_(backend_->control_period_s()),
      has_ground_truth_(backend_->has_ground_truth()),
      integrator_(backend_->integrator()),
      thread_([this] { ControlLoop(); }) {}

RobotOwner::~RobotOwner() {
  Shutdown();
}

std::vector<std::string> RobotOwner::CheckDrop(const plant::DropSettings& settings) const {
  return backend_->CheckDrop(settings);
}

std::optional<ServiceError> RobotOwner::Start(std::shared_ptr<MotionSequence> sequence) {
  {
    std::lock_guard lock(mutex_);
    if (shutdown_) {
      return ServiceError{grpc::StatusCode::UNAVAILABLE,
                          reason::kServerShuttingDown,
                          "the server is shutting down; no new sequence starts",
                          {}};
    }
    if (pending_ || running_) {
      const std::string& busy_with = (running_ ? running_ : pending_)->operation();
      return ServiceError{grpc::StatusCode::ABORTED,
                          reason::kRobotBusy,
                          "the robot is busy with " + busy_with +
                              "; one motion sequence runs at a time (Stop it or wait)",
                          {{"operation", busy_with}}};
    }
    pending_ = sequence;
    state_ = v1::MOTION_STATE_RUNNING;
    start_time_ = NowTimestamp();
    sequence_t_s_.store(0.0);
    // Reset here, not on the control thread: a Stop that arrives before the sequence's
    // first tick must not be lost.
    stop_reason_.store(StopReason::kNone);
    google::longrunning::Operation operation;
    operation.set_name(sequence->operation());
    *operation.mutable_metadata() =
        sequence->Metadata(v1::MOTION_STATE_RUNNING, 0.0, start_time_, nullptr);
    operations_.Put(operation);
  }
  wake_.notify_all();
  return std::nullopt;
}

std::optional<std::string> RobotOwner::Stop(StopReason reason, const std::string& operation) {
  std::lock_guard lock(mutex_);
  const auto& current = running_ ? running_ : pending_;
  if (!current || (!operation.empty() && current->operation() != operation)) return std::nullopt;
  StopReason expected = StopReason::kNone;
  // The first reason wins: a Stop followed by the client going away is still a Stop.
  stop_reason_.compare_exchange_strong(expected, reason);
  return current->operation();
}

bool RobotOwner::WaitIdle(std::chrono::system_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  return idle_.wait_until(lock, deadline, [&] { return !pending_ && !running_; });
}

v1::RobotStatus RobotOwner::Status() const {
  v1::RobotStatus status;
  status.set_backend(backend_name_);
  status.set_control_period_s(control_period_s_);
  status.set_integrator(integrator_);
  status.set_realtime(options_.realtime);
  std::lock_guard lock(mutex_);
  // The backend object belongs to the control thread; connected() of the simulated robot
  // is a constant, and the Galil link will publish its own atomic flag.
  status.set_connected(true);
  status.set_motion_state(state_);
  if (const auto& current = running_ ? running_ : pending_) {
    v1::Sequence* sequence = status.mutable_current_sequence();
    sequence->set_operation(current->operation());
    sequence->set_kind(current->kind());
    sequence->set_t_s(sequence_t_s_.load());
    *sequence->mutable_start_time() = start_time_;
  }
  if (last_fault_) *status.mutable_last_fault() = *last_fault_;
  return status;
}

void RobotOwner::Shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (!shutdown_) {
      shutdown_ = true;
      StopReason expected = StopReason::kNone;
      if (running_ || pending_)
        stop_reason_.compare_exchange_strong(expected, StopReason::kShutdown);
    }
  }
  wake_.notify_all();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

void RobotOwner::ControlLoop() {
  for (;;) {
    std::shared_ptr<MotionSequence> sequence;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return pending_ || shutdown_; });
      if (!pending_) return;  // shutdown with nothing queued
      running_ = std::move(pending_);
      pending_.reset();
      sequence = running_;
    }
    RunSequence(sequence);
  }
}

ServiceError RobotOwner::StopError(StopReason reason, const std::string& operation) const {
  const std::map<std::string, std::string> metadata{{"operation", operation}};
  switch (reason) {
    case StopReason::kClientCancelled:
      return {grpc::StatusCode::CANCELLED, reason::kClientCancelled,
              "the client cancelled the call; the sequence ended with the motors holding",
              metadata};
    case StopReason::kDeadlineExceeded:
      return {grpc::StatusCode::DEADLINE_EXCEEDED, reason::kDeadlineExceeded,
              "the call's deadline passed; the sequence ended with the motors holding", metadata};
    case StopReason::kShutdown:
      return {grpc::StatusCode::CANCELLED, reason::kServerShuttingDown,
              "the server is shutting down; the sequence ended with the motors holding", metadata};
    case StopReason::kStopRequest:
    case StopReason::kNone:
      break;
  }
  return {grpc::StatusCode::CANCELLED, reason::kStopped,
          "stopped on request; the sequence ended with the motors holding", metadata};
}

void RobotOwner::RunSequence(const std::shared_ptr<MotionSequence>& sequence) {
  const std::string& name = sequence->operation();
  spdlog::info("sequence {} started (backend {})", name, backend_name_);
  const auto wall_start = std::chrono::steady_clock::now();
  Context context(*this, *sequence);
  std::string failure;
  std::optional<google::protobuf::Any> response;
  try {
    response = sequence->Run(context, &failure);
  } catch (const std::exception& e) {
    // A sequence must never take the control thread down with it.
    failure = std::string("the sequence failed: ") + e.what();
  }

  SequenceOutcome outcome;
  const StopReason reason = stop_reason_.load();
  const std::optional<std::string> fault =
      context.fault() ? context.fault() : (failure.empty() ? std::nullopt : std::optional(failure));
  if (!response) {
    {
      std::lock_guard lock(mutex_);
      state_ = v1::MOTION_STATE_STOPPING;
    }
    context.set_holding();
    if (fault) {
      // A faulted robot is commanded to hold at once (the Galil would keep its servo loops
      // on the positions; a faulted simulation refuses to advance).
      context.Hold();
      outcome.error = ServiceError{grpc::StatusCode::INTERNAL,
                                   reason::kRobotFault,
                                   "the robot faulted: " + *fault + "; motors holding",
                                   {{"operation", name}, {"fault", *fault}}};
      v1::Fault record;
      record.set_message(*fault);
      record.set_operation(name);
      record.set_t_s(context.t_s());
      *record.mutable_time() = NowTimestamp();
      std::lock_guard lock(mutex_);
      last_fault_ = record;
    } else {
      // The safe stop: hold where the motors are, for hold_s, with telemetry flowing.
      const long hold_ticks = std::lround(options_.hold_s / control_period_s_);
      for (long k = 0; k < hold_ticks; ++k) {
        context.Sample();
        if (!context.Hold()) break;
      }
      context.Sample();
      outcome.error = StopError(reason, name);
    }
  } else {
    outcome.response = *response;
  }

  const google::protobuf::Timestamp end_time = NowTimestamp();
  google::longrunning::Operation operation;
  operation.set_name(name);
  operation.set_done(true);
  google::protobuf::Timestamp start_time;
  {
    std::lock_guard lock(mutex_);
    start_time = start_time_;
  }
  *operation.mutable_metadata() =
      sequence->Metadata(v1::MOTION_STATE_IDLE, sequence_t_s_.load(), start_time, &end_time);
  if (outcome.error) {
    *operation.mutable_error() = ToRpcStatus(*outcome.error);
  } else {
    *operation.mutable_response() = outcome.response;
  }
  {
    // One step for every observer: the Operation is done exactly when the robot is idle.
    std::lock_guard lock(mutex_);
    operations_.Put(operation);
    running_.reset();
    state_ = v1::MOTION_STATE_IDLE;
    stop_reason_.store(StopReason::kNone);
  }
  idle_.notify_all();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (outcome.error) {
    spdlog::warn("sequence {} ended {} {} at t = {:.3f} s after {:.3f} s: {}", name,
                 StatusCodeName(outcome.error->code), outcome.error->reason, context.t_s(), wall_s,
                 outcome.error->message);
  } else {
    spdlog::info("sequence {} done at t = {:.3f} s after {:.3f} s", name, context.t_s(), wall_s);
  }
  // Last: the call that started it ends only once the robot reports idle.
  sequence->Finish(outcome);
}

}  // namespace kurmet::server
