// What the link makes of a data record and of a motor command, as pure functions of the
// configuration (configs/galil.yaml): the record's sensors in SI, the readings the host sees
// (plant::SensorReadings), the contour increments that carry the motor setpoints, and the
// command lines of the servo settings. The configuration is one ParseGalilConfig accepted
// (its axes and inputs are in range: the functions index the record by them).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "galil/data_record.hpp"
#include "galil/galil_config.hpp"
#include "galil/result.hpp"
#include "plant/parameter_range.hpp"
#include "plant/plant_parameters.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::galil {

/// The sensors of one record in SI, by the configuration's wiring and scales.
struct RecordSensors {
  std::array<double, plant::kNumMotors> motor_angle_rad{};  // motor side, MotorCommand's order
  double boom_yaw_rad = 0;                                  // theta_B1
  double boom_pitch_rad = 0;                                // theta_B2 (pi/2 when level)
  double torso_pitch_rad = 0;
  std::array<double, 4> joint_angle_rad{};  // right hip, right knee, left hip, left knee
  std::array<bool, 2> foot_contact{};       // right, left
};

/// Motor encoders: counts * 2 pi / motors.encoder_counts_per_rev of each motor's axis.
/// Auxiliary encoders: counts * 2 pi / counts_per_rev + zero_rad. Potentiometers: the axis
/// block's analog field in volts (AnalogInputVolts), minus offset_v, over v_per_rad. Foot
/// switches: the digital input's bit, inverted unless active_high.
RecordSensors DecodeRecordSensors(const DataRecord& record, const GalilConfig& config);

/// What the host sees: the record's sensors encoded as the host's plant model reads them
/// (its encoder resolutions, potentiometer scale and ADC, host_sensors), so that
/// plant::DecodeSensors returns DecodeRecordSensors' angles within half a count and half an
/// ADC step of the host's model; joint angles beyond the host ADC's range saturate as on
/// the simulated robot. t_s: robot time, from the unwrapped sample counter.
plant::SensorReadings ToSensorReadings(const DataRecord& record, const GalilConfig& config,
                                       const plant::SensorParameters& host_sensors, double t_s);

/// The record's 16-bit sample counter unwrapped onto the samples counted so far:
/// previous_samples plus the step from previous_samples' counter to sample_number, taken mod
/// 65536 in [-32768, 32767]. A step <= 0 (a duplicate record, or a stale one: UDP records
/// can come late or out of order) is a problem; the caller drops that record and keeps
/// previous_samples. Records must come at most 32767 samples apart (16 s at TM 500).
Result<std::int64_t> UnwrapSampleNumber(std::int64_t previous_samples, std::uint16_t sample_number);

/// The motor encoder counts of a motor angle, not rounded: rad * counts_per_rev / 2 pi.
double MotorRadToCounts(double motor_rad, const GalilConfig& config);

/// Per axis A-D.
using AxisCounts = std::array<std::int32_t, kNumAxes>;

/// The positions the contour has been commanded to so far, per axis A-D, counts. Every
/// segment's increment is the rounded setpoint minus this, so the increments add up to the
/// rounded setpoint exactly: the rounding's remainder is carried to the next tick, and no
/// count is lost over any number of ticks.
struct ContourFeed {
  std::array<std::int64_t, kNumAxes> commanded_counts{};
};

/// The feed of a contour that starts at the controller's reference positions (a contour's
/// increments are relative to each axis' reference when CM starts it).
ContourFeed StartContourFeed(const DataRecord& record);

/// The controller's position range (32-bit counts).
inline constexpr plant::Range kPositionRange_counts{-2147483647.0, 2147483647.0};

/// The next contour segment (CD's increments, per axis A-D) for motor setpoints (rad, motor
/// side): round(MotorRadToCounts(setpoint)) - feed->commanded_counts of the motor's axis,
/// *feed advanced to the rounded setpoints. A non-finite setpoint, one beyond
/// kPositionRange_counts or an increment beyond kContourIncrementArg's range is a problem
/// naming the motor, and *feed is left as it was.
Result<AxisCounts> NextContourSegment(const plant::MotorCommand& command, const GalilConfig& config,
                                      ContourFeed* feed);

/// The CD line of a segment: "CD 10,20,-30,40" (each increment within kContourIncrementArg).
Result<std::string> FormatContourSegment(const AxisCounts& increments);

/// The servo settings the link sends at connect, one command a line: "TM 500", then KP, KD,
/// KI, TL, TK and ER with the same value on every axis ("KP 61.75,61.75,61.75,61.75"),
/// "OE 1,1,1,1" (so that an error beyond ER turns the motor off), and "AQ n,2" for each
/// potentiometer's analog input (±10 V, as AnalogInputVolts decodes it).
Result<std::vector<std::string>> ServoSetupCommands(const GalilConfig& config);

}  // namespace kurmet::galil
