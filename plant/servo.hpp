// What the Galil DMC-4040 and the AZBDC20A8 amplifiers do between the host and the motors:
// a discrete PD position loop per motor at the servo rate (App. B, Fig. B.2) whose output is
// the commanded current, limited by the amplifier's peak / continuous current rating.
//
// Peak / continuous limit (Table A.8): the amplifier gives up to the peak current for at most
// peak_duration_s, then folds back to the continuous current until it has cooled. We model
// this with an I^2 t accumulator: heat' = i^2 - i_cont^2 (never below zero); while the heat is
// below (i_peak^2 - i_cont^2) * t_peak the limit is i_peak, otherwise i_cont. From cold this
// allows exactly t_peak seconds at the peak current.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

struct ServoState {
  double previous_error_rad = 0;  // motor side
  bool has_previous_error = false;
  double amplifier_heat_a2s = 0;
};

inline double AmplifierCurrentLimit(const AmplifierParameters& a, const ServoState& s) {
  const double capacity =
      (a.peak_current_a * a.peak_current_a - a.continuous_current_a * a.continuous_current_a) *
      a.peak_duration_s;
  // A relative margin so that summing the heat sample by sample, with its round-off, allows
  // exactly peak_duration_s / servo period samples at the peak.
  constexpr double kRoundOffMargin = 1e-9;
  return s.amplifier_heat_a2s < capacity * (1.0 - kRoundOffMargin) ? a.peak_current_a
                                                                   : a.continuous_current_a;
}

/// One servo sample: commanded current from the setpoint and the measured motor angle
/// (both motor side), clamped to the amplifier limit; advances the amplifier heat over
/// the sample period the current will be held for.
inline double ServoSample(const PositionLoopParameters& loop, const AmplifierParameters& amp,
                          ServoState& s, double setpoint_rad, double measured_rad) {
  const double error = setpoint_rad - measured_rad;
  const double error_rate =
      s.has_previous_error ? (error - s.previous_error_rad) / loop.servo_period_s : 0.0;
  s.previous_error_rad = error;
  s.has_previous_error = true;
  const double limit = AmplifierCurrentLimit(amp, s);
  const double current =
      std::clamp(loop.proportional_gain_a_rad * error + loop.derivative_gain_a_s_rad * error_rate,
                 -limit, limit);
  const double i_cont = amp.continuous_current_a;
  s.amplifier_heat_a2s = std::max(
      0.0, s.amplifier_heat_a2s + (current * current - i_cont * i_cont) * loop.servo_period_s);
  return current;
}

/// Encoder quantisation: the angle the controller sees for a true angle.
inline double QuantizeAngle(double angle_rad, double counts_per_rev) {
  const double rad_per_count = 2.0 * std::numbers::pi / counts_per_rev;
  return std::round(angle_rad / rad_per_count) * rad_per_count;
}

}  // namespace kurmet::plant
