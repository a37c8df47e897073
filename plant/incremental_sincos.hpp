// Sine and cosine of joint angles that move little between evaluations.
//
// The integrator evaluates the plant at angles that differ from one evaluation to the next
// by at most a few hundredths of a radian, and six libm sincos calls per evaluation are a
// large share of its cost (docs/PERFORMANCE.md). An anchor keeps the exact sine and cosine of one
// angle; a nearby angle a = anchor + d uses the angle-sum identities with sin d and cos d
// from their Taylor series (truncation below 1e-20 for |d| <= kMaxStepRad). The anchor
// moves only when an angle leaves that range, and then to an exact libm evaluation, so
// errors never accumulate: results agree with std::sin / std::cos to an ulp or two.
#pragma once

#include <cmath>
#include <limits>

namespace kurmet::plant {

class IncrementalSinCos {
 public:
  static constexpr double kMaxStepRad = 1.0 / 16.0;

  /// sin(angle_rad) and cos(angle_rad).
  void Evaluate(double angle_rad, double& sin_out, double& cos_out) {
    const double d = angle_rad - anchor_rad_;
    if (!(std::abs(d) <= kMaxStepRad)) {  // also the first call (the anchor is NaN)
      anchor_rad_ = angle_rad;
      anchor_sin_ = std::sin(angle_rad);
      anchor_cos_ = std::cos(angle_rad);
      sin_out = anchor_sin_;
      cos_out = anchor_cos_;
      return;
    }
    const double d2 = d * d;
    // Taylor polynomials in Horner form: sin d through d^9, cos d through d^10. For
    // |d| <= 1/16 the first omitted terms, d^11/11! and d^12/12!, are below 2e-21.
    constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880;
    constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320,
                     c10 = -1.0 / 3628800;
    const double sin_d = d + d * d2 * (s3 + d2 * (s5 + d2 * (s7 + d2 * s9)));
    const double cos_d = 1.0 + d2 * (c2 + d2 * (c4 + d2 * (c6 + d2 * (c8 + d2 * c10))));
    sin_out = anchor_sin_ * cos_d + anchor_cos_ * sin_d;
    cos_out = anchor_cos_ * cos_d - anchor_sin_ * sin_d;
  }

 private:
  double anchor_rad_ = std::numeric_limits<double>::quiet_NaN();
  double anchor_sin_ = 0.0;
  double anchor_cos_ = 1.0;
};

}  // namespace kurmet::plant
