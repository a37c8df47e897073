#include "control/hop_events.hpp"

#include <algorithm>

namespace kurmet::control {

std::string EventKindName(HopEvent::Kind kind) {
  switch (kind) {
    case HopEvent::Kind::kTouchdown:
      return "touchdown";
    case HopEvent::Kind::kLiftoff:
      return "liftoff";
    case HopEvent::Kind::kTof:
      return "tof";
  }
  return "unknown";
}

bool HopEventDetector::FittedApexReached(double t, HopEvent* event) const {
  double apex_t = 0, apex_h = 0;
  // A flight that only falls (a release from rest) has no apex after its first fitted height.
  if (!fit_.Apex(&apex_t, &apex_h) || t < apex_t || apex_t <= flight_start_s_ + tof_.fit_skip_s) {
    return false;
  }
  *event = HopEvent{HopEvent::Kind::kTof, apex_t, apex_h};
  return true;
}

bool HopEventDetector::Update(double t, double h, double v, bool feet_on_ground, HopEvent* event) {
  bool fired = false;
  if (has_previous_) {
    if (in_flight_ && feet_on_ground) {
      *event = HopEvent{HopEvent::Kind::kTouchdown, t, h};
      fired = true;
    } else if (!in_flight_ && !feet_on_ground) {
      *event = HopEvent{HopEvent::Kind::kLiftoff, t, h};
      fired = true;
    } else if (in_flight_ && !tof_seen_ && tof_.ballistic_fit &&
               fit_.samples() >= tof_.min_fit_samples && FittedApexReached(t, event)) {
      tof_seen_ = true;
      fired = true;
    } else if (in_flight_ && !tof_seen_ && previous_velocity_m_s_ > 0.0 && v <= 0.0) {
      // Parabolic apex between the two samples: constant acceleration over the tick.
      const double dt = t - previous_t_s_;
      const double a = (v - previous_velocity_m_s_) / dt;
      const double tau = -previous_velocity_m_s_ / a;
      const double apex = previous_height_m_ + 0.5 * previous_velocity_m_s_ * tau;
      *event = HopEvent{HopEvent::Kind::kTof, previous_t_s_ + tau,
                        std::max(apex, std::max(flight_peak_height_m_, h))};
      tof_seen_ = true;
      fired = true;
    }
  }
  if (feet_on_ground || !has_previous_ || !in_flight_) {
    // A new flight (or none yet): its peak starts here.
    tof_seen_ = false;
    flight_peak_height_m_ = h;
    flight_start_s_ = t;
    fit_.Reset(t);
  } else {
    flight_peak_height_m_ = std::max(flight_peak_height_m_, h);
  }
  if (tof_.ballistic_fit && !feet_on_ground && t - flight_start_s_ >= tof_.fit_skip_s - 1e-12) {
    fit_.Add(t, h);
  }
  in_flight_ = !feet_on_ground;
  has_previous_ = true;
  previous_t_s_ = t;
  previous_height_m_ = h;
  previous_velocity_m_s_ = v;
  return fired;
}

}  // namespace kurmet::control
