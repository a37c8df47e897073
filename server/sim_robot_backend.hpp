// --robot sim: the simulated KURMET (plant::SimulatedRobot) on a validated plant model.
#pragma once

#include <memory>

#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "plant/simulated_robot.hpp"
#include "server/robot_backend.hpp"

namespace kurmet::server {

class SimRobotBackend final : public RobotBackend {
 public:
  SimRobotBackend(std::shared_ptr<const plant::PlantModel> model,
                  plant::IntegratorSettings integrator);

  std::string name() const override { return "sim"; }
  bool connected() const override { return true; }
  double control_period_s() const override;
  std::string integrator() const override { return integrator_.name; }
  bool has_ground_truth() const override { return true; }
  plant::RobotInterface& robot() override { return *robot_; }

  std::vector<std::string> CheckDrop(const plant::DropSettings& settings) const override;
  plant::RobotStatus PrepareDrop(const plant::DropSettings& settings,
                                 plant::MotorCommand* hold) override;

  plant::TorsoObservation ObserveTorso() override;
  plant::PlantSample GroundTruth() override;
  plant::DecodedSensors Sensors() override;

 private:
  std::shared_ptr<const plant::PlantModel> model_;
  plant::IntegratorSettings integrator_;
  std::unique_ptr<plant::SimulatedRobot> robot_;
};

}  // namespace kurmet::server
