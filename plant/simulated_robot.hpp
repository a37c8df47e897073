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
  /// A robot not yet prepared: Prepare() starts its simulation (until then Read() reads
  /// zeros and Write() / HoldMotors() fault).
  SimulatedRobot(std::shared_ptr<const PlantModel> model, const IntegratorSettings& integrator);
  /// The robot at the same tick, its simulation copied (PlantSimulator's copy): with a
  /// fixed-step integrator, written the same commands, the copy reads as the original would.
  SimulatedRobot(const SimulatedRobot& other);
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  std::string backend() const override { return "sim"; }
  double control_period_s() const override;
  /// Starts a fresh simulation in the held pose (MakeHeldPose) at t = 0; a fault is cleared.
  RobotStatus Prepare(const StartPose& pose, MotorCommand* holding) override;
  SensorReadings Read() override;
  RobotStatus Write(const MotorCommand& command) override;
  RobotStatus HoldMotors() override;

  /// Ground truth, for the workbench, telemetry and tests (a real robot has none); only
  /// once prepared.
  PlantSimulator& simulator() { return *simulator_; }
  bool prepared() const { return simulator_ != nullptr; }
  const PlantModel& model() const { return *model_; }
  const IntegratorSettings& integrator() const { return integrator_; }

 private:
  RobotStatus Tick(const MotorCommand& command);

  std::shared_ptr<const PlantModel> model_;
  IntegratorSettings integrator_;
  std::unique_ptr<PlantSimulator> simulator_;
  MotorCommand held_;  // the holding setpoints while holding_
  bool holding_ = false;
  bool fault_ = false;
  std::string fault_message_;
};

}  // namespace kurmet::plant
