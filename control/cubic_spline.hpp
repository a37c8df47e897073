// Cubic-spline motor trajectory (App. B, Eq. B.1-B.3): from (theta_m0, rate_m0) at t0 to
// (theta_md, 0) at t0 + T, then holding theta_md.
#pragma once

namespace kurmet::control {

class CubicSpline {
 public:
  /// Holds position_rad forever.
  static CubicSpline Hold(double position_rad);
  /// Starts at t0_s from start_rad with start_rate_rad_s, reaching target_rad at rest
  /// after duration_s (> 0).
  CubicSpline(double t0_s, double start_rad, double start_rate_rad_s, double target_rad,
              double duration_s);

  double Position(double t_s) const;
  double Rate(double t_s) const;
  double Acceleration(double t_s) const;
  bool Finished(double t_s) const { return t_s >= t0_s_ + duration_s_; }
  double target_rad() const { return target_rad_; }

 private:
  CubicSpline() = default;
  double t0_s_ = 0, duration_s_ = 0, target_rad_ = 0;
  double a0_ = 0, a1_ = 0, a2_ = 0, a3_ = 0;
};

}  // namespace kurmet::control
