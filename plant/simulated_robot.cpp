#include "plant/simulated_robot.hpp"

#include "plant/sensors.hpp"

namespace kurmet::plant {

SimulatedRobot::SimulatedRobot(std::shared_ptr<const PlantModel> model,
                               const IntegratorSettings& integrator,
                               const StateVector& initial_state, const HybridState& initial_hybrid)
    : simulator_(std::move(model), integrator, initial_state, initial_hybrid) {
  HoldMotors();
}

double SimulatedRobot::control_period_s() const {
  return simulator_.model().parameters.integration.control_period_s;
}

SensorReadings SimulatedRobot::Read() {
  const PlantEvaluation& eval = simulator_.Evaluate();
  return EncodeSensors(simulator_.model(), simulator_.time_s(), simulator_.state(), eval);
}

RobotStatus SimulatedRobot::Write(const MotorCommand& command) {
  if (fault_) return RobotStatus{false, fault_message_};
  for (double setpoint : command.motor_setpoint_rad) {
    if (!std::isfinite(setpoint)) {
      HoldMotors();
      return RobotStatus{false, "motor setpoint is not a finite number; motors holding"};
    }
  }
  const SimulationStatus s = simulator_.Tick(command.motor_setpoint_rad);
  if (!s.ok) {
    // A failed simulation is a faulted robot: it stays stopped.
    fault_ = true;
    fault_message_ = s.message;
    return RobotStatus{false, s.message};
  }
  held_ = command;
  return RobotStatus{};
}

RobotStatus SimulatedRobot::HoldMotors() {
  for (int a = 0; a < kNumMotors; ++a) {
    held_.motor_setpoint_rad[a] =
        QuantizeAngle(simulator_.state()[state_index::kMotorAngle + a],
                      simulator_.model().parameters.sensors.motor_encoder_counts_per_rev);
  }
  if (fault_) return RobotStatus{false, fault_message_};
  return RobotStatus{};
}

}  // namespace kurmet::plant
