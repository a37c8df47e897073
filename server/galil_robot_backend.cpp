#include "server/galil_robot_backend.hpp"

#include <stdexcept>
#include <utility>

namespace kurmet::server {

GalilRobotBackend::GalilRobotBackend(galil::GalilConfig config,
                                     std::shared_ptr<const plant::PlantModel> host_model)
    : model_(std::move(host_model)), link_(std::move(config), model_) {}

plant::PlantSample GalilRobotBackend::GroundTruth() {
  throw std::logic_error("the Galil link has no ground truth");
}

}  // namespace kurmet::server
