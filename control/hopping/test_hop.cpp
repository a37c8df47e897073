#include "control/hopping/test_hop.hpp"

#include "control/runner.hpp"
#include "plant/simulated_robot.hpp"

namespace kurmet::control {

TestHopController::TestHopController(const HoppingParameters& parameters,
                                     const plant::PlantModel& model, const TestHopStart& start,
                                     const HopThrust& thrust)
    : parameters_(parameters),
      machine_(parameters.state_machine, parameters.safety, model),
      start_(start),
      thrust_(thrust) {}

plant::StartPose TestHopController::start_pose() const {
  const ThighShank pose =
      machine_.TouchdownPose(machine_.VirtualLegAngle(start_.height_m, start_.velocity_m_s));
  return plant::StartPose{start_.height_m, pose.thigh, pose.shank, start_.velocity_m_s};
}

void TestHopController::Start(const plant::MotorCommand& holding, double control_period_s) {
  machine_.Start(holding, control_period_s, start_.height_m, start_.velocity_m_s);
  machine_.SetThrust(start_.warm_up ? *start_.warm_up : thrust_);
  outcome_.reset();
  warm_up_.reset();
}

void TestHopController::ContinueWith(const HopThrust& thrust) {
  thrust_ = thrust;
  machine_.SetThrust(thrust);
  stop_before_thrust_ = false;
}

ControlStatus TestHopController::Update(const Observation& o, plant::MotorCommand* command) {
  const int hops = start_.warm_up ? 2 : 1;
  if (o.t_s >= hops * kTestHopMaxDuration_s) {
    return ControlStatus::Fault("the test hop reached no TOF within its time");
  }
  HopTick tick = machine_.Update(o, command);
  if (tick.completed) {
    if (start_.warm_up && !warm_up_) {
      warm_up_ = tick.completed;
      machine_.SetThrust(thrust_);
      return tick.status;
    }
    outcome_ = tick.completed;
    return ControlStatus::Done();
  }
  if (stop_before_thrust_ && tick.status.state == ControlStatus::State::kRunning &&
      machine_.hops_completed() == hops - 1 && machine_.AwaitingThrust()) {
    return ControlStatus::Done();
  }
  return tick.status;
}

namespace {

RunSettings TestHopRunSettings() {
  RunSettings settings;
  settings.hold_s = 0.001;  // a failed test hop needs no safe stop to watch
  return settings;
}

TestHopResult ResultOf(const RunResult& run, const TestHopController& controller) {
  TestHopResult result;
  result.warm_up = controller.warm_up();
  if (run.end == RunResult::End::kCompleted && controller.outcome()) {
    result.outcome = controller.outcome();
  } else {
    result.failure = std::string(RunEndName(run.end)) + ": " + run.message;
  }
  return result;
}

}  // namespace

TestHopsFromOneStart::TestHopsFromOneStart(const std::shared_ptr<const plant::PlantModel>& model,
                                           const plant::IntegratorSettings& integrator,
                                           const HoppingParameters& parameters,
                                           const TestHopStart& start)
    : model_(model),
      integrator_(integrator),
      parameters_(parameters),
      start_(start),
      robot_(model, integrator),
      // The thrust is a placeholder until ContinueWith sets each test hop's.
      controller_(parameters_, *model, start, start.warm_up.value_or(HopThrust{})) {
  if (!plant::IsFixedStep(integrator_)) return;
  controller_.StopBeforeThrust();
  std::optional<RunState> state;
  const RunResult run =
      RunController(robot_, *model, controller_, {}, TestHopRunSettings(), &state);
  // Done without an outcome: stopped at the touchdown.
  if (run.end == RunResult::End::kCompleted && !controller_.outcome()) {
    state_.emplace(std::move(*state));
  }
}

TestHopResult TestHopsFromOneStart::Run(const HopThrust& thrust) const {
  if (!state_) return RunTestHop(model_, integrator_, parameters_, start_, thrust);
  plant::SimulatedRobot robot(robot_);
  TestHopController controller(controller_);
  RunState state(*state_);
  controller.ContinueWith(thrust);
  return ResultOf(ContinueRun(robot, controller, state, {}, TestHopRunSettings()), controller);
}

TestHopResult RunTestHop(const std::shared_ptr<const plant::PlantModel>& model,
                         const plant::IntegratorSettings& integrator,
                         const HoppingParameters& parameters, const TestHopStart& start,
                         const HopThrust& thrust) {
  plant::SimulatedRobot robot(model, integrator);
  TestHopController controller(parameters, *model, start, thrust);
  return ResultOf(RunController(robot, *model, controller, {}, TestHopRunSettings()), controller);
}

}  // namespace kurmet::control
