// The drop test of Sec. 2.5.2: the torso held at a height with the legs servoed to a
// configuration, released at t = 0 with the motors holding their positions.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "plant/hop_events.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_sample.hpp"
#include "plant/plant_state.hpp"

namespace kurmet::plant {

struct DropSettings {
  double torso_height_m = 0.60;  // Sec. 2.5.2 nominal
  double thigh_deg = -10.0;      // link angle theta_t (relative to the torso)
  double shank_deg = 10.0;       // link angle theta_s
  double duration_s = 3.0;
};

/// Problems with the settings, each naming the field and its allowed range; empty if valid.
std::vector<std::string> CheckDropSettings(const PlantModel& model, const DropSettings& s);

/// A held robot at rest: boom at the height, links at the angles, each USEA loaded to carry
/// its leg against gravity, motor setpoints that hold the motors there.
struct HeldPose {
  StateVector state = StateVector::Zero();
  std::array<double, kNumActuators> motor_setpoints_rad{};
};
HeldPose MakeHeldPose(const PlantModel& model, double torso_height_m, double thigh_rad,
                      double shank_rad);

struct DropResult {
  SimulationStatus status;
  std::vector<HopEvent> events;
  double settled_torso_height_m = 0;
  IntegratorStats integrator_stats;
};

/// Runs the drop; on_sample (optional) receives the ground truth at every tick, t = 0 first.
DropResult RunDrop(std::shared_ptr<const PlantModel> model, const DropSettings& settings,
                   const IntegratorSettings& integrator,
                   const std::function<void(const PlantSample&)>& on_sample = {});

}  // namespace kurmet::plant
