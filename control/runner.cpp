#include "control/runner.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

namespace kurmet::control {

const char* RunEndName(RunResult::End end) {
  switch (end) {
    case RunResult::End::kCompleted:
      return "completed";
    case RunResult::End::kStopped:
      return "stopped";
    case RunResult::End::kControllerFault:
      return "controller fault";
    case RunResult::End::kRobotFault:
      return "robot fault";
  }
  return "unknown";
}

RunResult RunController(plant::RobotInterface& robot, const plant::PlantModel& model,
                        Controller& controller, const RunHooks& hooks, const RunSettings& settings,
                        std::optional<RunState>* end_state) {
  plant::MotorCommand holding;
  if (const plant::RobotStatus prepared = robot.Prepare(controller.start_pose(), &holding);
      !prepared.ok) {
    RunResult result;
    result.end = RunResult::End::kRobotFault;
    result.message = "cannot prepare the robot: " + prepared.message;
    robot.HoldMotors();
    return result;
  }
  controller.Start(holding, robot.control_period_s());
  RunState state{HostEstimator(model, settings.estimator), holding, 0.0, std::nullopt};
  RunResult result = ContinueRun(robot, controller, state, hooks, settings);
  if (end_state) end_state->emplace(std::move(state));
  return result;
}

RunResult ContinueRun(plant::RobotInterface& robot, Controller& controller, RunState& state,
                      const RunHooks& hooks, const RunSettings& settings) {
  RunResult result;
  result.t_s = state.t_s;
  const auto observe = [&](bool holding_now) {
    const Observation o = state.estimator.Update(robot.Read());
    if (hooks.on_observation) hooks.on_observation(o, holding_now);
    return o;
  };

  std::optional<plant::MotorCommand> next = std::move(state.unsent);
  state.unsent.reset();
  for (;;) {
    if (next) {
      if (hooks.stop_requested && hooks.stop_requested()) {
        result.end = RunResult::End::kStopped;
        break;
      }
      const plant::RobotStatus written = robot.Write(*next);
      if (hooks.after_tick) hooks.after_tick(result.t_s + robot.control_period_s());
      if (!written.ok) {
        result.end = RunResult::End::kRobotFault;
        result.message = written.message;
        robot.HoldMotors();
        return result;
      }
    }
    const Observation o = state.estimator.Update(robot.Read());
    result.t_s = state.t_s = o.t_s;
    if (o.event) result.events.push_back(*o.event);
    plant::MotorCommand command = state.holding;
    ControlStatus status;
    try {
      status = controller.Update(o, &command);
    } catch (const std::exception& e) {
      // A controller must never leave the motors driving: its failure is a fault.
      status = ControlStatus::Fault(std::string("the controller failed: ") + e.what());
    }
    if (hooks.on_observation) hooks.on_observation(o, false);
    if (status.state == ControlStatus::State::kDone) {
      state.unsent = command;
      return result;
    }
    if (status.state == ControlStatus::State::kFault) {
      result.end = RunResult::End::kControllerFault;
      result.message = status.message;
      break;
    }
    next = command;
  }

  // The safe stop: hold where the motors are for hold_s (at least one tick), observations
  // flowing.
  const long hold_ticks = std::max(1L, std::lround(settings.hold_s / robot.control_period_s()));
  for (long k = 0; k < hold_ticks; ++k) {
    const Observation o = observe(true);
    const plant::RobotStatus held = robot.HoldMotors();
    if (hooks.after_tick) hooks.after_tick(o.t_s + robot.control_period_s());
    if (!held.ok) {
      result.end = RunResult::End::kRobotFault;
      result.message = held.message;
      return result;
    }
  }
  observe(true);
  return result;
}

}  // namespace kurmet::control
