#include "control/hopping/motor_current_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace kurmet::control {

void MotorCurrentMonitor::Start(const plant::MotorCommand& holding) {
  amplifier_ = {};
  setpoint_rad_ = holding.motor_setpoint_rad;
  has_previous_ = false;
}

MotorCurrents MotorCurrentMonitor::Update(
    const std::array<double, plant::kNumMotors>& measured_motor_rad,
    const plant::MotorCommand& next, double period_s) {
  const plant::PlantParameters& p = model_.parameters;
  const plant::AmplifierParameters& amp = p.amplifier;
  MotorCurrents out;
  std::array<double, plant::kNumMotors> delivered_a{};
  for (int a = 0; a < plant::kNumMotors; ++a) {
    const double error = setpoint_rad_[a] - measured_motor_rad[a];
    const double rate_error =
        has_previous_ ? -(measured_motor_rad[a] - previous_measured_rad_[a]) / period_s : 0.0;
    const double command = std::abs(p.position_loop.proportional_gain_a_rad * error +
                                    p.position_loop.derivative_gain_a_s_rad * rate_error);
    out.peak_command_a = std::max(out.peak_command_a, command);
    out.saturated = out.saturated || command >= amp.peak_current_a;
    const double limit = plant::AmplifierCurrentLimit(amp, amplifier_[a]);
    out.folded_back = out.folded_back || limit < amp.peak_current_a;
    delivered_a[a] = std::min(command, limit);
    double& heat = amplifier_[a].amplifier_heat_a2s;
    heat = std::max(0.0, heat + (delivered_a[a] * delivered_a[a] -
                                 amp.continuous_current_a * amp.continuous_current_a) *
                                    period_s);
  }
  for (int leg = 0; leg < plant::kNumLegs; ++leg) {
    const double sum = delivered_a[2 * leg] + delivered_a[2 * leg + 1];
    out.supply_limited = out.supply_limited || sum > model_.motor.leg_supply_current_bound_a;
  }
  previous_measured_rad_ = measured_motor_rad;
  setpoint_rad_ = next.motor_setpoint_rad;
  has_previous_ = true;
  return out;
}

}  // namespace kurmet::control
