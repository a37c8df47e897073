#include "server/sim_robot_backend.hpp"

#include <numbers>

namespace kurmet::server {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The robot in the held pose of a drop, at t = 0: exactly the start of plant::RunDrop, so
// that a drop on the server gives the events the plant library gives.
std::unique_ptr<plant::SimulatedRobot> MakeHeldRobot(
    const std::shared_ptr<const plant::PlantModel>& model,
    const plant::IntegratorSettings& integrator, const plant::DropSettings& s,
    plant::MotorCommand* hold) {
  const plant::HeldPose pose = plant::MakeHeldPose(
      *model, s.torso_height_m, s.thigh_deg * kDegToRad, s.shank_deg * kDegToRad);
  if (hold) hold->motor_setpoint_rad = pose.motor_setpoints_rad;
  return std::make_unique<plant::SimulatedRobot>(model, integrator, pose.state,
                                                 plant::InitialHybridState(*model));
}

}  // namespace

SimRobotBackend::SimRobotBackend(std::shared_ptr<const plant::PlantModel> model,
                                 plant::IntegratorSettings integrator)
    : model_(std::move(model)),
      integrator_(std::move(integrator)),
      // Until the first sequence the robot hangs in the nominal drop pose.
      robot_(MakeHeldRobot(model_, integrator_, plant::DropSettings{}, nullptr)) {}

double SimRobotBackend::control_period_s() const {
  return model_->parameters.integration.control_period_s;
}

std::vector<std::string> SimRobotBackend::CheckDrop(const plant::DropSettings& settings) const {
  return plant::CheckDropSettings(*model_, settings);
}

plant::RobotStatus SimRobotBackend::PrepareDrop(const plant::DropSettings& settings,
                                                plant::MotorCommand* hold) {
  robot_ = MakeHeldRobot(model_, integrator_, settings, hold);
  return plant::RobotStatus{};
}

plant::TorsoObservation SimRobotBackend::ObserveTorso() {
  return plant::ObserveTorso(robot_->simulator());
}

plant::PlantSample SimRobotBackend::GroundTruth() {
  return plant::SamplePlant(robot_->simulator());
}

plant::DecodedSensors SimRobotBackend::Sensors() {
  return plant::DecodeSensors(*model_, robot_->Read());
}

}  // namespace kurmet::server
