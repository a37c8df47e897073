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
  return tick.status;
}

TestHopResult RunTestHop(const std::shared_ptr<const plant::PlantModel>& model,
                         const plant::IntegratorSettings& integrator,
                         const HoppingParameters& parameters, const TestHopStart& start,
                         const HopThrust& thrust) {
  plant::SimulatedRobot robot(model, integrator);
  TestHopController controller(parameters, *model, start, thrust);
  RunSettings settings;
  settings.hold_s = 0.001;  // a failed test hop needs no safe stop to watch
  const RunResult run = RunController(robot, *model, controller, {}, settings);
  TestHopResult result;
  result.warm_up = controller.warm_up();
  if (run.end == RunResult::End::kCompleted && controller.outcome()) {
    result.outcome = controller.outcome();
  } else {
    result.failure = std::string(RunEndName(run.end)) + ": " + run.message;
  }
  return result;
}

}  // namespace kurmet::control
