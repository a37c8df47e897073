// A second-order Butterworth low-pass filter for a signal sampled at a fixed rate (bilinear
// transform with the cut-off pre-warped): the host's filter for velocities obtained by
// differencing quantised encoder angles.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kurmet::control {

class LowPassFilter {
 public:
  /// cutoff_hz in (0, sample_rate_hz / 2).
  LowPassFilter(double cutoff_hz, double sample_rate_hz) {
    if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
      throw std::invalid_argument("low-pass cut-off must lie in (0, Nyquist)");
    }
    const double k = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
    const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
    b0_ = k * k * norm;
    a1_ = 2.0 * (k * k - 1.0) * norm;
    a2_ = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  }

  /// The filter at rest at this value (output = input = value in its memory).
  void Reset(double value) { x1_ = x2_ = y1_ = y2_ = value; }

  double Update(double x) {
    const double y = b0_ * (x + 2.0 * x1_ + x2_) - a1_ * y1_ - a2_ * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y;
    return y;
  }

 private:
  double b0_ = 0, a1_ = 0, a2_ = 0;  // b1 = 2 b0, b2 = b0
  double x1_ = 0, x2_ = 0, y1_ = 0, y2_ = 0;
};

}  // namespace kurmet::control
