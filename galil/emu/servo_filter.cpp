#include "galil/emu/servo_filter.hpp"

#include <algorithm>
#include <cmath>

namespace kurmet::galil::emu {

double FilterVolts(const ServoGains& g, AxisServoState& s, std::int64_t error_counts,
                   double sample_s) {
  const double e = static_cast<double>(error_counts);
  const double pd_units = g.kp * e + g.kd * (e - static_cast<double>(s.previous_error_counts));
  s.previous_error_counts = error_counts;
  // KI z / (2 (z - 1)): half of KI times the sum of the errors up to this sample, its output
  // held within IL (the integrator does not wind up beyond it).
  s.error_sum_counts += e;
  double integral_v = 0.5 * g.ki * s.error_sum_counts * kVoltsPerFilterUnit;
  const double il = std::abs(g.integrator_limit_v);
  if (g.ki > 0 && std::abs(integral_v) > il) {
    integral_v = std::copysign(il, integral_v);
    s.error_sum_counts = 2.0 * integral_v / (g.ki * kVoltsPerFilterUnit);
  }
  const double raw_v = pd_units * kVoltsPerFilterUnit + integral_v;
  const double tl = g.torque_limit_v;
  const double tk = g.peak_torque_limit_v;
  double limit = tl;
  if (tk > tl) {
    const double capacity = (tk * tk - tl * tl) * kPeakTorqueDuration_s;
    limit = s.peak_heat_v2s < capacity ? tk : tl;
  }
  limit = std::min(limit, kFilterFullScale_v);
  const double v = std::clamp(raw_v, -limit, limit);
  s.peak_heat_v2s = std::max(0.0, s.peak_heat_v2s + (v * v - tl * tl) * sample_s);
  return v;
}

double AmplifierCurrent(const plant::AmplifierParameters& amplifier, plant::ServoState& state,
                        double command_v, double sample_s) {
  const double limit = plant::AmplifierCurrentLimit(amplifier, state);
  const double current = std::clamp(command_v * AmplifierGainAPerV(amplifier), -limit, limit);
  const double i_cont = amplifier.continuous_current_a;
  state.amplifier_heat_a2s =
      std::max(0.0, state.amplifier_heat_a2s + (current * current - i_cont * i_cont) * sample_s);
  return current;
}

void ResetFilter(AxisServoState& state) {
  state.previous_error_counts = 0;
  state.error_sum_counts = 0;
}

}  // namespace kurmet::galil::emu
