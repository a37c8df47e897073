// What a controller sees at a tick: the host's view of the robot, built from
// RobotInterface::Read() alone (decoded sensors and host-side estimates), the same on the
// simulated robot and on the Galil. Ground truth never appears here.
#pragma once

#include <array>
#include <optional>

#include "control/hop_events.hpp"
#include "plant/sensors.hpp"

namespace kurmet::control {

/// The torso as the host estimates it (App. C, Sec. 6.2).
struct TorsoEstimate {
  double height_m = 0;                 // Eq. C.1 from the boom pitch encoder
  double vertical_velocity_m_s = 0;    // (L + l/2) cos(e) de/dt, de/dt differenced and filtered
  double horizontal_velocity_m_s = 0;  // Eq. C.2, the yaw rate differenced and filtered
  std::array<bool, plant::kNumLegs> foot_contact{};  // debounced foot switches (right, left)
  bool feet_on_ground = false;                       // either foot
};

struct Observation {
  double t_s = 0;  // robot time since the sequence started
  plant::DecodedSensors sensors;
  TorsoEstimate torso;
  std::optional<HopEvent> event;  // the hop event detected at this tick, if any
};

}  // namespace kurmet::control
