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
  std::string integrator() const override { return robot_.integrator().name; }
  bool has_ground_truth() const override { return true; }
  plant::SimulatedRobot& robot() override { return robot_; }
  const plant::PlantModel& model() const override { return *model_; }
  plant::PlantSample GroundTruth() override;

 private:
  std::shared_ptr<const plant::PlantModel> model_;
  plant::SimulatedRobot robot_;
};

}  // namespace kurmet::server
