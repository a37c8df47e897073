#include "galil/emu/galil_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kurmet::galil::emu {
namespace {

/// The counts of an angle, 0 for a non-finite one, within the controller's 32-bit range.
std::int64_t Counts(double angle_rad, double counts_per_rev) {
  const double counts = std::round(angle_rad * counts_per_rev / (2.0 * std::numbers::pi));
  if (!std::isfinite(counts)) return 0;
  return static_cast<std::int64_t>(std::clamp(counts, -2147483647.0, 2147483647.0));
}

}  // namespace

double QuantizeAnalogInput(double volts) {
  if (!std::isfinite(volts)) return 0.0;
  const double steps = std::round(volts / kAnalogInputStep_v);
  // The converter's codes run from -2048 to 2047 steps.
  const double max_steps = (1 << (kAnalogInputBits - 1)) - 1;
  return std::clamp(steps, -max_steps - 1, max_steps) * kAnalogInputStep_v;
}

GalilInputs ReadGalilInputs(const GalilConfig& config, const plant::PlantModel& model,
                            const plant::StateVector& y,
                            const plant::SensorReadings& plant_sensors) {
  GalilInputs in;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    in.motor_counts[config.motor_axis[m]] =
        Counts(y[plant::state_index::kMotorAngle + m], config.motor_counts_per_rev);
  }
  const auto aux = [&](const AuxEncoderConfig& e, double angle_rad) {
    in.aux_counts[e.axis] = Counts(angle_rad - e.zero_rad, e.counts_per_rev);
  };
  aux(config.boom_yaw, y[plant::kBoomYaw]);
  // theta_B2 = boom elevation + pi/2 (pi/2 when the boom is level, App. C).
  aux(config.boom_pitch, y[plant::kBoomElevation] + 0.5 * std::numbers::pi);
  aux(config.torso, model.parameters.torso.locked_pitch_rad);
  for (int j = 0; j < 4; ++j) {
    const PotentiometerConfig& p = config.potentiometers[j];
    in.analog_v[p.analog_input - 1] =
        QuantizeAnalogInput(p.offset_v + p.v_per_rad * y[plant::kRightHip + j]);
  }
  for (int leg = 0; leg < 2; ++leg) {
    const FootSwitchConfig& s = config.foot_switches[leg];
    in.digital[s.digital_input - 1] = plant_sensors.foot_contact[leg] == s.active_high;
  }
  return in;
}

}  // namespace kurmet::galil::emu
