#include "control/cubic_spline.hpp"

#include <stdexcept>

namespace kurmet::control {

CubicSpline CubicSpline::Hold(double position_rad) {
  CubicSpline s;
  s.target_rad_ = position_rad;
  s.a0_ = position_rad;
  return s;
}

CubicSpline::CubicSpline(double t0_s, double start_rad, double start_rate_rad_s, double target_rad,
                         double duration_s)
    : t0_s_(t0_s), duration_s_(duration_s), target_rad_(target_rad) {
  if (!(duration_s > 0.0)) throw std::invalid_argument("cubic spline duration must be positive");
  const double T = duration_s, d = target_rad - start_rad;
  a0_ = start_rad;  // Eq. B.3
  a1_ = start_rate_rad_s;
  a2_ = 3.0 / (T * T) * d - 2.0 / T * start_rate_rad_s;
  a3_ = -2.0 / (T * T * T) * d + 1.0 / (T * T) * start_rate_rad_s;
}

double CubicSpline::Position(double t) const {
  if (t >= t0_s_ + duration_s_) return target_rad_;
  const double tau = t < t0_s_ ? 0.0 : t - t0_s_;
  return a0_ + tau * (a1_ + tau * (a2_ + tau * a3_));
}

double CubicSpline::Rate(double t) const {
  if (t >= t0_s_ + duration_s_) return 0.0;
  const double tau = t < t0_s_ ? 0.0 : t - t0_s_;
  return a1_ + tau * (2.0 * a2_ + 3.0 * tau * a3_);
}

double CubicSpline::Acceleration(double t) const {
  if (t >= t0_s_ + duration_s_) return 0.0;
  const double tau = t < t0_s_ ? 0.0 : t - t0_s_;
  return 2.0 * a2_ + 6.0 * tau * a3_;
}

}  // namespace kurmet::control
