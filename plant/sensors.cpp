#include "plant/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kurmet::plant {
namespace {

double FromAdc(const SensorParameters& s, std::int32_t code) {
  const double full_scale = std::pow(2.0, s.adc_bits) - 1.0;
  return s.adc_min_v + (s.adc_max_v - s.adc_min_v) * code / full_scale;
}

}  // namespace

double CountsToAngle(std::int64_t counts, double counts_per_rev) {
  return static_cast<double>(counts) * 2.0 * std::numbers::pi / counts_per_rev;
}

std::int64_t AngleToCounts(double angle_rad, double counts_per_rev) {
  return std::llround(angle_rad / (2.0 * std::numbers::pi) * counts_per_rev);
}

std::int32_t ToAdc(const SensorParameters& s, double volts) {
  const double full_scale = std::pow(2.0, s.adc_bits) - 1.0;
  const double code = std::round((volts - s.adc_min_v) / (s.adc_max_v - s.adc_min_v) * full_scale);
  return static_cast<std::int32_t>(std::clamp(code, 0.0, full_scale));
}

SensorReadings EncodeSensors(const PlantModel& model, double t_s, const StateVector& y,
                             const PlantEvaluation& eval) {
  const SensorParameters& s = model.parameters.sensors;
  SensorReadings r;
  r.t_s = t_s;
  for (int a = 0; a < kNumMotors; ++a) {
    r.motor_counts[a] =
        AngleToCounts(y[state_index::kMotorAngle + a], s.motor_encoder_counts_per_rev);
  }
  r.boom_yaw_counts = AngleToCounts(y[kBoomYaw], s.boom_encoder_counts_per_rev);
  r.boom_pitch_counts =
      AngleToCounts(y[kBoomElevation] + 0.5 * std::numbers::pi, s.boom_encoder_counts_per_rev);
  r.torso_counts =
      AngleToCounts(model.parameters.torso.locked_pitch_rad, s.torso_encoder_counts_per_rev);
  for (int j = 0; j < 4; ++j) {
    r.joint_potentiometer_adc[j] =
        ToAdc(s, s.potentiometer_offset_v + s.potentiometer_v_per_rad * y[kRightHip + j]);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    r.foot_contact[leg] = eval.foot_force_W_n[leg].z() > s.contact_switch_threshold_n;
  }
  return r;
}

DecodedSensors DecodeSensors(const PlantModel& model, const SensorReadings& r) {
  const SensorParameters& s = model.parameters.sensors;
  DecodedSensors d;
  for (int a = 0; a < kNumMotors; ++a) {
    d.motor_angle_rad[a] = CountsToAngle(r.motor_counts[a], s.motor_encoder_counts_per_rev);
  }
  d.boom_yaw_rad = CountsToAngle(r.boom_yaw_counts, s.boom_encoder_counts_per_rev);
  d.boom_pitch_rad = CountsToAngle(r.boom_pitch_counts, s.boom_encoder_counts_per_rev);
  d.torso_pitch_rad = CountsToAngle(r.torso_counts, s.torso_encoder_counts_per_rev);
  for (int j = 0; j < 4; ++j) {
    d.joint_angle_rad[j] = (FromAdc(s, r.joint_potentiometer_adc[j]) - s.potentiometer_offset_v) /
                           s.potentiometer_v_per_rad;
  }
  d.foot_contact = r.foot_contact;
  // Eq. C.1: h = s + (L + l/2) sin(theta_B2 - pi/2).
  d.torso_height_m = TorsoHeight(model, d.boom_pitch_rad - 0.5 * std::numbers::pi);
  return d;
}

}  // namespace kurmet::plant
