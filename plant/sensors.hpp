// The sensors as the host sees them (Sec. 2.2.2): quantised encoders, potentiometers through
// the 12-bit ADC, foot contact switches; and the host-side decoding, including the torso
// height of App. C (with L + l/2 from the model, NOTES.md).
#pragma once

#include <array>

#include "plant/plant_dynamics.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::plant {

/// Encodes the plant state (eval must hold CalcForces at y) into sensor readings.
SensorReadings EncodeSensors(const PlantModel& model, double t_s, const StateVector& y,
                             const PlantEvaluation& eval);

/// Decoded readings in SI units.
struct DecodedSensors {
  std::array<double, kNumMotors> motor_angle_rad{};  // motor side
  double boom_yaw_rad = 0;
  double boom_pitch_rad = 0;  // theta_B2
  double torso_pitch_rad = 0;
  std::array<double, 4> joint_angle_rad{};  // from the potentiometers
  std::array<bool, 2> foot_contact{};
  double torso_height_m = 0;  // Eq. C.1
};

DecodedSensors DecodeSensors(const PlantModel& model, const SensorReadings& readings);

/// Counts <-> angle for an encoder with the given resolution.
double CountsToAngle(std::int64_t counts, double counts_per_rev);
std::int64_t AngleToCounts(double angle_rad, double counts_per_rev);

/// The ADC's code for volts: round((volts - adc_min_v) / (adc_max_v - adc_min_v) *
/// (2^adc_bits - 1)), saturated to 0 .. 2^adc_bits - 1.
std::int32_t ToAdc(const SensorParameters& s, double volts);

}  // namespace kurmet::plant
