#include "server/sim_robot_backend.hpp"

namespace kurmet::server {

SimRobotBackend::SimRobotBackend(std::shared_ptr<const plant::PlantModel> model,
                                 plant::IntegratorSettings integrator)
    : model_(model), robot_(std::move(model), std::move(integrator)) {}

plant::PlantSample SimRobotBackend::GroundTruth() {
  return plant::SamplePlant(robot_.simulator());  // the runner has prepared the robot
}

}  // namespace kurmet::server
