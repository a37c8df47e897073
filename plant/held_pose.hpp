// The held start of a sequence (Sec. 2.5.2): the torso held at a height, the legs servoed to
// a pose, each USEA loaded to carry its leg, the motors holding. The simulated robot's
// Prepare() starts there.
#pragma once

#include <array>

#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::plant {

/// A held robot at rest: boom at the height, links at the angles, each USEA loaded to carry
/// its leg against gravity, motor setpoints that hold the motors there.
struct HeldPose {
  StateVector state = StateVector::Zero();
  std::array<double, kNumActuators> motor_setpoints_rad{};
};
HeldPose MakeHeldPose(const PlantModel& model, const StartPose& pose);

/// The highest torso height a pose may be held at: 90 % of the boom's reach above the pivot.
double MaxHeldTorsoHeight(const PlantModel& model);

/// The height of the lowest foot contact point in the held pose (negative: in the ground).
double LowestFootPointHeight(const PlantModel& model, const StartPose& pose);

}  // namespace kurmet::plant
