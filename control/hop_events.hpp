// Touchdown, lift-off and top-of-flight events from a stream of tick samples (Sec. 3.1):
// touchdown is the first tick with the feet on the ground after a flight, lift-off the first
// tick with both feet off after a stance, and TOF the apex of the torso height in flight:
// once per flight, when the vertical velocity turns from rising to falling, with the apex
// time interpolated between the two ticks around the sign change (constant acceleration)
// and the apex height the higher of the interpolated one and the highest height seen in
// the flight (a quantised, filtered signal lags behind its apex; the peak it saw does not).
// The same detector runs on the host's estimates (control) and on the ground truth (tests,
// benchmarks).
#pragma once

#include <string>
#include <vector>

namespace kurmet::control {

struct HopEvent {
  enum class Kind { kTouchdown, kLiftoff, kTof };
  Kind kind;
  double t_s;
  double torso_height_m;
};

/// "touchdown", "liftoff", "tof".
std::string EventKindName(HopEvent::Kind kind);

class HopEventDetector {
 public:
  /// Feed one sample per tick; returns true and fills *event when an event happened.
  bool Update(double t_s, double torso_height_m, double torso_vertical_velocity_m_s,
              bool feet_on_ground, HopEvent* event);

 private:
  bool has_previous_ = false;
  bool in_flight_ = true;
  bool tof_seen_ = false;  // in this flight
  double flight_peak_height_m_ = 0;
  double previous_t_s_ = 0;
  double previous_height_m_ = 0;
  double previous_velocity_m_s_ = 0;
};

}  // namespace kurmet::control
