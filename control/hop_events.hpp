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

#include "control/ballistic_apex.hpp"

namespace kurmet::control {

struct HopEvent {
  enum class Kind { kTouchdown, kLiftoff, kTof };
  Kind kind;
  double t_s;
  double torso_height_m;
};

/// "touchdown", "liftoff", "tof".
std::string EventKindName(HopEvent::Kind kind);

/// How the top of flight is found.
struct TofDetection {
  // false: where the vertical velocity turns from rising to falling (above). true: where a
  // parabola fitted through the flight's heights since lift-off peaks (Sec. 6.2): predicted
  // from the heights alone, so it fires at the apex tick rather than a filter delay after
  // it, with the velocity's sign change as the fallback for a flight too short to fit.
  bool ballistic_fit = false;
  double fit_skip_s = 0.03;  // heights this soon after lift-off are left out (legs settling)
  int min_fit_samples = 30;  // the fit is trusted from this many heights on
};

class HopEventDetector {
 public:
  explicit HopEventDetector(const TofDetection& tof = {}) : tof_(tof) {}

  /// Feed one sample per tick; returns true and fills *event when an event happened.
  bool Update(double t_s, double torso_height_m, double torso_vertical_velocity_m_s,
              bool feet_on_ground, HopEvent* event);

 private:
  bool FittedApexReached(double t_s, HopEvent* event) const;

  TofDetection tof_;
  BallisticApexFit fit_;
  double flight_start_s_ = 0;
  bool has_previous_ = false;
  bool in_flight_ = true;
  bool tof_seen_ = false;  // in this flight
  double flight_peak_height_m_ = 0;
  double previous_t_s_ = 0;
  double previous_height_m_ = 0;
  double previous_velocity_m_s_ = 0;
};

}  // namespace kurmet::control
