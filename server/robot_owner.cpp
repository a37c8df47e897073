#include "server/robot_owner.hpp"

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <pthread.h>
#include <sched.h>

#include <cmath>
#include <cstring>

#include "control/runner.hpp"
#include "server/sequence_proto.hpp"

namespace kurmet::server {

google::protobuf::Timestamp NowTimestamp() {
  return google::protobuf::util::TimeUtil::GetCurrentTime();
}

RobotOwner::RobotOwner(std::unique_ptr<RobotBackend> backend, TelemetryHub& hub,
                       OperationStore& operations, RobotOwnerOptions options)
    : backend_(std::move(backend)),
      hub_(hub),
      operations_(operations),
      options_(options),
      backend_name_(backend_->name()),
      control_period_s_(backend_->robot().control_period_s()),
      has_ground_truth_(backend_->has_ground_truth()),
      integrator_(backend_->integrator()),
      model_(backend_->model()),
      thread_([this] { ControlLoop(); }) {}

RobotOwner::~RobotOwner() {
  Shutdown();
}

std::variant<google::longrunning::Operation, ServiceError> RobotOwner::Start(
    std::shared_ptr<SequenceJob> job) {
  google::longrunning::Operation operation;
  {
    std::lock_guard lock(mutex_);
    if (shutdown_) {
      return ServiceError{grpc::StatusCode::UNAVAILABLE,
                          reason::kServerShuttingDown,
                          "the server is shutting down; no new sequence starts",
                          {}};
    }
    if (pending_ || running_) {
      const std::string& busy_with = (running_ ? running_ : pending_)->operation;
      return ServiceError{grpc::StatusCode::ABORTED,
                          reason::kRobotBusy,
                          "the robot is busy with " + busy_with +
                              "; one motion sequence runs at a time (Stop it or wait)",
                          {{"operation", busy_with}}};
    }
    job->backend = backend_name_;
    pending_ = job;
    state_ = v1::MOTION_STATE_RUNNING;
    start_time_ = NowTimestamp();
    sequence_t_s_.store(0.0);
    // Reset here, not on the control thread: a Stop that arrives before the sequence's
    // first tick must not be lost.
    stop_reason_.store(StopReason::kNone);
    operation.set_name(job->operation);
    *operation.mutable_metadata() =
        job->Metadata(v1::MOTION_STATE_RUNNING, 0.0, start_time_, nullptr);
    operations_.Put(operation);
  }
  wake_.notify_all();
  return operation;
}

std::optional<std::string> RobotOwner::Stop(StopReason reason, const std::string& operation) {
  std::lock_guard lock(mutex_);
  const auto& current = running_ ? running_ : pending_;
  if (!current || (!operation.empty() && current->operation != operation)) return std::nullopt;
  StopReason expected = StopReason::kNone;
  // The first reason wins: a Stop followed by the client going away is still a Stop.
  stop_reason_.compare_exchange_strong(expected, reason);
  return current->operation;
}

RobotOwner::EmergencyStopRequest RobotOwner::EmergencyStop() {
  EmergencyStopRequest request;
  {
    std::lock_guard lock(mutex_);
    motors_off_requested_ = true;
    request.request = ++motors_off_requests_;
    if (const auto& current = running_ ? running_ : pending_) {
      // An emergency stop overrides any reason given before it.
      stop_reason_.store(StopReason::kEmergencyStop);
      request.stopped = current->operation;
    }
  }
  // A Galil being prepared (its legs servoed to the pose) gives up at its next exchange.
  backend_->RequestAbort();
  wake_.notify_all();
  return request;
}

std::optional<bool> RobotOwner::WaitMotorsOff(std::uint64_t request,
                                              std::chrono::system_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  if (!idle_.wait_until(lock, deadline, [&] { return motors_off_served_ >= request; })) {
    return std::nullopt;
  }
  return motors_off_;
}

bool RobotOwner::TurnMotorsOffIfRequested() {
  std::uint64_t serving = 0;
  {
    std::lock_guard lock(mutex_);
    if (!motors_off_requested_) return false;
    motors_off_requested_ = false;
    serving = motors_off_requests_;
  }
  const bool off = backend_->MotorsOff();
  spdlog::warn("emergency stop: {} ({})", off ? "motors off" : "no motors to turn off",
               backend_name_);
  {
    std::lock_guard lock(mutex_);
    motors_off_served_ = serving;
    motors_off_ = off;
  }
  idle_.notify_all();
  return true;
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
  // The backend object belongs to the control thread; connected() is the one call any
  // thread may make (a constant for the simulated robot, an atomic flag for the Galil link).
  status.set_connected(backend_->connected());
  status.set_motion_state(state_);
  if (const auto& current = running_ ? running_ : pending_) {
    v1::Sequence* sequence = status.mutable_current_sequence();
    sequence->set_operation(current->operation);
    sequence->set_kind(current->kind->name);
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
  if (options_.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = options_.realtime_priority;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
      spdlog::warn(
          "control thread: SCHED_FIFO priority {} refused ({}); its ticks may come "
          "late when the host is loaded",
          options_.realtime_priority, std::strerror(rc));
    } else {
      spdlog::info("control thread: SCHED_FIFO priority {}", options_.realtime_priority);
    }
  }
  for (;;) {
    std::shared_ptr<SequenceJob> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return pending_ || shutdown_ || motors_off_requested_; });
      if (motors_off_requested_ && !pending_) {
        lock.unlock();
        TurnMotorsOffIfRequested();
        continue;
      }
      if (!pending_) return;  // shutdown with nothing queued
      // An emergency stop asked before this sequence began: it ends without moving.
      if (motors_off_requested_) stop_reason_.store(StopReason::kEmergencyStop);
      running_ = std::move(pending_);
      pending_.reset();
      job = running_;
    }
    RunSequence(job);
  }
}

void RobotOwner::SetState(v1::MotionState state) {
  std::lock_guard lock(mutex_);
  state_ = state;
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
    case StopReason::kEmergencyStop:
      return {grpc::StatusCode::CANCELLED, reason::kEmergencyStop,
              "emergency stop: the sequence ended with the motors turned off (a simulated robot "
              "holds them)",
              metadata};
    case StopReason::kStopRequest:
    case StopReason::kNone:
      break;
  }
  return {grpc::StatusCode::CANCELLED, reason::kStopped,
          "stopped on request; the sequence ended with the motors holding", metadata};
}

void RobotOwner::RunSequence(const std::shared_ptr<SequenceJob>& job) {
  const std::string& name = job->operation;
  spdlog::info("sequence {} ({}) started (backend {})", name, job->kind->name, backend_name_);
  const auto wall_start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(control_period_s_);
  long sequence_tick = 0;  // ticks since the sequence started
  bool stopping = false;
  std::unique_ptr<control::SequenceController> controller;
  // The kind's step records completed so far, onto the stream (after every tick and at the end).
  const auto push_steps = [&] {
    if (!controller) return;
    for (const auto& step : controller->TakeSteps()) {
      job->stream->PushStep(
          std::make_shared<const v1::SequenceUpdate>(StepToProto(*job->kind, step)));
    }
  };

  control::RunHooks hooks;
  hooks.on_observation = [&](const control::Observation& o, bool holding) {
    if (holding && !stopping) {
      stopping = true;
      SetState(v1::MOTION_STATE_STOPPING);
    }
    if (!holding && o.event) job->stream->PushEvent(*o.event);
    sequence_t_s_.store(o.t_s);
    // Telemetry, only when someone wants a sample at this tick (ground truth evaluates the
    // plant).
    SampleNeeds needs = hub_.NeedsAt(tick_);
    const bool own = job->stream_decimation > 0 && sequence_tick % job->stream_decimation == 0;
    if (own) {
      needs.ground_truth |= job->stream_needs.ground_truth;
      needs.sensors |= job->stream_needs.sensors;
    }
    if (!needs.any()) return;
    auto sample = std::make_shared<RobotSample>();
    sample->t_s = o.t_s;
    sample->operation = name;
    sample->motors_holding = holding;
    if (needs.ground_truth) sample->ground_truth = backend_->GroundTruth();
    if (needs.sensors) sample->sensors = o;
    const SharedSample shared = std::move(sample);
    hub_.Publish(tick_, shared);
    if (own) job->stream->PushSample(shared);
  };
  bool motors_off = false;  // an emergency stop acted during this sequence
  hooks.stop_requested = [&] {
    // The emergency stop acts here, on the control thread that owns the robot; the runner
    // then ends the sequence (a hold the link refuses once its motors are off).
    motors_off = TurnMotorsOffIfRequested() || motors_off;
    return stop_reason_.load() != StopReason::kNone;
  };
  hooks.after_tick = [&](double t_s) {
    ++sequence_tick;
    ++tick_;
    push_steps();
    sequence_t_s_.store(t_s);
    if (options_.realtime) {
      std::this_thread::sleep_until(wall_start +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        period * static_cast<double>(sequence_tick)));
    }
  };
  control::RunSettings settings;
  settings.hold_s = options_.hold_s;

  control::RunResult run;
  try {
    controller = job->spec->MakeController();
    if (stop_reason_.load() == StopReason::kEmergencyStop) {
      motors_off = TurnMotorsOffIfRequested() || motors_off;
      run.end = control::RunResult::End::kStopped;
    } else {
      run = control::RunController(backend_->robot(), model_, *controller, hooks, settings);
      push_steps();  // the last step may complete at the tick that ends the run
      if (run.end != control::RunResult::End::kRobotFault) backend_->EndSequence();
    }
  } catch (const std::exception& e) {
    // Nothing may take the control thread down; the robot is told to hold.
    run.end = control::RunResult::End::kRobotFault;
    run.message = std::string("the sequence failed: ") + e.what();
    backend_->robot().HoldMotors();
  }

  SequenceOutcome outcome;
  const double t_s = sequence_t_s_.load();
  if (motors_off || stop_reason_.load() == StopReason::kEmergencyStop) {
    // Whatever the runner made of the motors going off, this sequence ended by the stop.
    TurnMotorsOffIfRequested();
    run.end = control::RunResult::End::kStopped;
  }
  switch (run.end) {
    case control::RunResult::End::kCompleted: {
      v1::SequenceResult result = ResultToProto(*job->kind, run, *controller, integrator_);
      result.set_samples_dropped(job->stream->samples_dropped());
      outcome.response.PackFrom(result);
      break;
    }
    case control::RunResult::End::kStopped:
      outcome.error = StopError(stop_reason_.load(), name);
      break;
    case control::RunResult::End::kControllerFault:
    case control::RunResult::End::kRobotFault: {
      const bool robot = run.end == control::RunResult::End::kRobotFault;
      const bool disconnected = robot && !backend_->connected();
      if (!robot && controller) {
        // What the controller reached before its fault (the hops before a fall) still counts.
        v1::SequenceResult result = ResultToProto(*job->kind, run, *controller, integrator_);
        result.set_samples_dropped(job->stream->samples_dropped());
        outcome.partial_response.emplace().PackFrom(result);
      }
      if (disconnected) {
        outcome.error =
            ServiceError{grpc::StatusCode::UNAVAILABLE,
                         reason::kRobotDisconnected,
                         "the link to the robot was lost: " + run.message +
                             "; the controller's watchdog stops the motors, and the next "
                             "sequence reconnects",
                         {{"operation", name}, {"fault", run.message}}};
      } else {
        outcome.error =
            ServiceError{grpc::StatusCode::INTERNAL,
                         robot ? reason::kRobotFault : reason::kControllerFault,
                         std::string(robot ? "the robot faulted: " : "the controller faulted: ") +
                             run.message + "; motors holding",
                         {{"operation", name}, {"fault", run.message}}};
      }
      v1::Fault record;
      record.set_message(run.message);
      record.set_operation(name);
      record.set_t_s(t_s);
      *record.mutable_time() = NowTimestamp();
      std::lock_guard lock(mutex_);
      last_fault_ = record;
      break;
    }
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
  *operation.mutable_metadata() = job->Metadata(v1::MOTION_STATE_IDLE, t_s, start_time, &end_time);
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
                 StatusCodeName(outcome.error->code), outcome.error->reason, t_s, wall_s,
                 outcome.error->message);
  } else {
    spdlog::info("sequence {} done at t = {:.3f} s after {:.3f} s", name, t_s, wall_s);
  }
  // Last: the call that started it ends only once the robot reports idle.
  job->stream->Finish(outcome);
}

}  // namespace kurmet::server
