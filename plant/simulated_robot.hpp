// The simulated robot: the plant simulator behind the robot interface, as the Galil link
// will be. Sensors come out quantised exactly as the host would see them.
#pragma once

#include <memory>

#include "plant/plant_simulator.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::plant {

class SimulatedRobot final : public RobotInterface {
 public:
  SimulatedRobot(std::shared_ptr<const PlantModel> model, const IntegratorSettings& integrator,
                 const StateVector& initial_state, const HybridState& initial_hybrid);

  std::string backend() const override { return "sim"; }
  double control_period_s() const override;
  SensorReadings Read() override;
  RobotStatus Write(const MotorCommand& command) override;
  RobotStatus HoldMotors() override;

  /// Ground truth, for the workbench and tests (a real robot has none).
  PlantSimulator& simulator() { return simulator_; }

 private:
  RobotStatus Tick(const MotorCommand& command);

  PlantSimulator simulator_;
  MotorCommand held_;  // the holding setpoints while holding_
  bool holding_ = false;
  bool fault_ = false;
  std::string fault_message_;
};

}  // namespace kurmet::plant
