#include "plant/simulated_robot.hpp"

#include <cmath>

#include "plant/held_pose.hpp"
#include "plant/sensors.hpp"

namespace kurmet::plant {

SimulatedRobot::SimulatedRobot(std::shared_ptr<const PlantModel> model,
                               const IntegratorSettings& integrator,
                               const StateVector& initial_state, const HybridState& initial_hybrid)
    : model_(std::move(model)),
      integrator_(integrator),
      simulator_(
          std::make_unique<PlantSimulator>(model_, integrator_, initial_state, initial_hybrid)) {}

SimulatedRobot::SimulatedRobot(std::shared_ptr<const PlantModel> model,
                               const IntegratorSettings& integrator)
    : model_(std::move(model)),
      integrator_(integrator),
      fault_(true),
      fault_message_("the simulated robot has not been prepared") {}

SimulatedRobot::SimulatedRobot(const SimulatedRobot& other)
    : RobotInterface(other),
      model_(other.model_),
      integrator_(other.integrator_),
      simulator_(other.simulator_ ? std::make_unique<PlantSimulator>(*other.simulator_) : nullptr),
      held_(other.held_),
      holding_(other.holding_),
      fault_(other.fault_),
      fault_message_(other.fault_message_) {}

double SimulatedRobot::control_period_s() const {
  return model_->parameters.integration.control_period_s;
}

RobotStatus SimulatedRobot::Prepare(const StartPose& pose, MotorCommand* holding) {
  const HeldPose held = MakeHeldPose(*model_, pose);
  simulator_ = std::make_unique<PlantSimulator>(model_, integrator_, held.state,
                                                InitialHybridState(*model_));
  holding->motor_setpoint_rad = held.motor_setpoints_rad;
  held_ = *holding;
  holding_ = true;
  fault_ = false;
  fault_message_.clear();
  return RobotStatus{};
}

SensorReadings SimulatedRobot::Read() {
  if (!simulator_) return SensorReadings{};
  // The forces at the current state are in the simulator's cache after every tick.
  return EncodeSensors(*model_, simulator_->time_s(), simulator_->state(),
                       simulator_->EvalForces());
}

RobotStatus SimulatedRobot::Tick(const MotorCommand& command) {
  if (fault_) return RobotStatus{false, fault_message_};
  const SimulationStatus s = simulator_->Tick(command.motor_setpoint_rad);
  if (!s.ok()) {
    // A failed simulation is a faulted robot: it stays stopped.
    fault_ = true;
    fault_message_ = s.message;
    return RobotStatus{false, s.message};
  }
  return RobotStatus{};
}

RobotStatus SimulatedRobot::Write(const MotorCommand& command) {
  for (double setpoint : command.motor_setpoint_rad) {
    if (!std::isfinite(setpoint)) {
      // Never drive towards a bad setpoint: this tick holds the motors instead.
      const RobotStatus held = HoldMotors();
      return RobotStatus{
          false, held.ok ? "motor setpoint is not a finite number; motors holding" : held.message};
    }
  }
  holding_ = false;
  return Tick(command);
}

RobotStatus SimulatedRobot::HoldMotors() {
  if (!simulator_) return RobotStatus{false, fault_message_};
  if (!holding_) {
    for (int a = 0; a < kNumMotors; ++a) {
      held_.motor_setpoint_rad[a] =
          QuantizeAngle(simulator_->state()[state_index::kMotorAngle + a],
                        model_->parameters.sensors.motor_encoder_counts_per_rev);
    }
    holding_ = true;
  }
  return Tick(held_);
}

}  // namespace kurmet::plant
