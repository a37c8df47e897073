#include "plant/simulated_robot.hpp"

#include <cmath>

#include "plant/sensors.hpp"

namespace kurmet::plant {

SimulatedRobot::SimulatedRobot(std::shared_ptr<const PlantModel> model,
                               const IntegratorSettings& integrator,
                               const StateVector& initial_state, const HybridState& initial_hybrid)
    : simulator_(std::move(model), integrator, initial_state, initial_hybrid) {}

double SimulatedRobot::control_period_s() const {
  return simulator_.model().parameters.integration.control_period_s;
}

SensorReadings SimulatedRobot::Read() {
  // The forces at the current state are in the simulator's cache after every tick.
  return EncodeSensors(simulator_.model(), simulator_.time_s(), simulator_.state(),
                       simulator_.EvalForces());
}

RobotStatus SimulatedRobot::Tick(const MotorCommand& command) {
  if (fault_) return RobotStatus{false, fault_message_};
  const SimulationStatus s = simulator_.Tick(command.motor_setpoint_rad);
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
  if (!holding_) {
    for (int a = 0; a < kNumMotors; ++a) {
      held_.motor_setpoint_rad[a] =
          QuantizeAngle(simulator_.state()[state_index::kMotorAngle + a],
                        simulator_.model().parameters.sensors.motor_encoder_counts_per_rev);
    }
    holding_ = true;
  }
  return Tick(held_);
}

}  // namespace kurmet::plant
