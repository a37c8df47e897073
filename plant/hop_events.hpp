// Touchdown, lift-off and top-of-flight events from a stream of tick samples (Sec. 3.1):
// touchdown is the first tick with ground force after a flight, lift-off the first tick
// with none after a stance, and TOF the apex of the torso height in flight, interpolated
// between the two ticks around the sign change of the vertical velocity.
#pragma once

#include <string>
#include <vector>

namespace kurmet::plant {

struct HopEvent {
  enum class Kind { kTouchdown, kLiftoff, kTof };
  Kind kind;
  double t_s;
  double torso_height_m;
};

std::string EventKindName(HopEvent::Kind kind);

class HopEventDetector {
 public:
  /// Feed one sample per tick; returns true and fills *event when an event happened.
  bool Update(double t_s, double torso_height_m, double torso_vertical_velocity_m_s,
              bool feet_loaded, HopEvent* event);

 private:
  bool has_previous_ = false;
  bool in_flight_ = true;
  double previous_t_s_ = 0;
  double previous_height_m_ = 0;
  double previous_velocity_m_s_ = 0;
};

}  // namespace kurmet::plant
