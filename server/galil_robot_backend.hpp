// --robot galil://HOST[:PORT]: the real KURMET (or galil-emu) through the Galil DMC-4040
// link. The host's model is the plant configuration's, ticking at the link's contour
// segment (2^DT servo samples, not the simulated robot's 1 ms), so that the estimators
// filter at the rate the observations come. Hardware has no ground truth.
#pragma once

#include <memory>
#include <string>

#include "galil/galil_link.hpp"
#include "plant/plant_model.hpp"
#include "server/robot_backend.hpp"

namespace kurmet::server {

class GalilRobotBackend final : public RobotBackend {
 public:
  GalilRobotBackend(galil::GalilConfig config, std::shared_ptr<const plant::PlantModel> host_model);

  std::string name() const override { return "galil"; }
  bool connected() const override { return link_.connected(); }
  std::string integrator() const override { return ""; }
  bool has_ground_truth() const override { return false; }
  galil::GalilLink& robot() override { return link_; }
  const plant::PlantModel& model() const override { return *model_; }
  plant::PlantSample GroundTruth() override;
  bool MotorsOff() override { return link_.MotorsOff(); }
  void RequestAbort() override { link_.RequestAbort(); }
  void EndSequence() override { (void)link_.EndSequence(); }

 private:
  std::shared_ptr<const plant::PlantModel> model_;
  galil::GalilLink link_;
};

}  // namespace kurmet::server
