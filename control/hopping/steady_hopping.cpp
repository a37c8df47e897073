#include "control/hopping/steady_hopping.hpp"

#include "plant/simulated_robot.hpp"

namespace kurmet::control {

SteadyHoppingController::SteadyHoppingController(const HoppingParameters& parameters,
                                                 const plant::PlantModel& model,
                                                 const SteadyHoppingSettings& settings)
    : machine_(parameters.state_machine, parameters.safety, model), settings_(settings) {}

plant::StartPose SteadyHoppingController::start_pose() const {
  const ThighShank pose =
      machine_.TouchdownPose(machine_.VirtualLegAngle(settings_.start_height_m, 0));
  return plant::StartPose{settings_.start_height_m, pose.thigh, pose.shank, 0.0};
}

HopThrust SteadyHoppingController::ThrustOf(double diff_motor_rad) const {
  // Eq. 3.1-3.2: the thigh thrusts by comm + diff, the shank by comm - diff.
  return {settings_.comm_motor_rad + diff_motor_rad, settings_.comm_motor_rad - diff_motor_rad};
}

void SteadyHoppingController::Start(const plant::MotorCommand& holding, double control_period_s) {
  machine_.Start(holding, control_period_s, settings_.start_height_m, 0.0);
  diff_motor_rad_ = settings_.start_diff_motor_rad;
  machine_.SetThrust(ThrustOf(diff_motor_rad_));
  hops_.clear();
}

ControlStatus SteadyHoppingController::Update(const Observation& o, plant::MotorCommand* command) {
  const HopTick tick = machine_.Update(o, command);
  if (tick.status.state == ControlStatus::State::kFault) return tick.status;
  if (tick.completed) {
    hops_.push_back(*tick.completed);
    if (static_cast<int>(hops_.size()) >= settings_.hops) return ControlStatus::Done();
    diff_motor_rad_ += settings_.velocity_gain_rad_m_s * tick.completed->velocity_m_s;
    machine_.SetThrust(ThrustOf(diff_motor_rad_));
  }
  return tick.status;
}

SteadyHoppingResult RunSteadyHopping(const std::shared_ptr<const plant::PlantModel>& model,
                                     const plant::IntegratorSettings& integrator,
                                     const HoppingParameters& parameters,
                                     const SteadyHoppingSettings& settings, const RunHooks& hooks) {
  plant::SimulatedRobot robot(model, integrator);
  SteadyHoppingController controller(parameters, *model, settings);
  RunSettings run_settings;
  run_settings.hold_s = 0.001;  // a run that failed needs no safe stop to watch
  const RunResult run = RunController(robot, *model, controller, hooks, run_settings);
  SteadyHoppingResult result;
  result.hops = controller.hops();
  result.completed = run.end == RunResult::End::kCompleted;
  result.stopped = run.end == RunResult::End::kStopped;
  if (!result.completed) result.failure = std::string(RunEndName(run.end)) + ": " + run.message;
  return result;
}

}  // namespace kurmet::control
