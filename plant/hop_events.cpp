#include "plant/hop_events.hpp"

namespace kurmet::plant {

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

bool HopEventDetector::Update(double t, double h, double v, bool feet_loaded, HopEvent* event) {
  bool fired = false;
  if (has_previous_) {
    if (in_flight_ && feet_loaded) {
      *event = HopEvent{HopEvent::Kind::kTouchdown, t, h};
      fired = true;
    } else if (!in_flight_ && !feet_loaded) {
      *event = HopEvent{HopEvent::Kind::kLiftoff, t, h};
      fired = true;
    } else if (in_flight_ && previous_velocity_m_s_ > 0.0 && v <= 0.0) {
      // Parabolic apex between the two samples: constant acceleration over the tick.
      const double dt = t - previous_t_s_;
      const double a = (v - previous_velocity_m_s_) / dt;
      const double tau = -previous_velocity_m_s_ / a;
      *event = HopEvent{HopEvent::Kind::kTof, previous_t_s_ + tau,
                        previous_height_m_ + 0.5 * previous_velocity_m_s_ * tau};
      fired = true;
    }
  }
  in_flight_ = !feet_loaded;
  has_previous_ = true;
  previous_t_s_ = t;
  previous_height_m_ = h;
  previous_velocity_m_s_ = v;
  return fired;
}

}  // namespace kurmet::plant
