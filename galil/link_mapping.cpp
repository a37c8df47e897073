#include "galil/link_mapping.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "galil/number_format.hpp"
#include "plant/sensors.hpp"

namespace kurmet::galil {
namespace {

constexpr std::int64_t kSampleNumberModulus = 65536;
// OE 1: the motor off when the position error exceeds ER (galil.md §2.3).
constexpr double kOffOnPositionError = 1;
// AQ n,2: analog input n reads ±10 V, the range AnalogInputVolts decodes (galil.md §2.4).
constexpr int kAnalogRangeTenVolts = 2;

double AuxAngle(const DataRecord& record, const AuxEncoderConfig& e) {
  return plant::CountsToAngle(record.axes[e.axis].aux_counts, e.counts_per_rev) + e.zero_rad;
}

}  // namespace

RecordSensors DecodeRecordSensors(const DataRecord& record, const GalilConfig& config) {
  RecordSensors s;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    s.motor_angle_rad[m] = plant::CountsToAngle(record.axes[config.motor_axis[m]].motor_counts,
                                                config.motor_counts_per_rev);
  }
  s.boom_yaw_rad = AuxAngle(record, config.boom_yaw);
  s.boom_pitch_rad = AuxAngle(record, config.boom_pitch);
  s.torso_pitch_rad = AuxAngle(record, config.torso);
  for (std::size_t j = 0; j < s.joint_angle_rad.size(); ++j) {
    const PotentiometerConfig& p = config.potentiometers[j];
    const double volts = AnalogInputVolts(record.axes[p.analog_input - 1].analog_raw);
    s.joint_angle_rad[j] = (volts - p.offset_v) / p.v_per_rad;
  }
  for (std::size_t f = 0; f < s.foot_contact.size(); ++f) {
    const FootSwitchConfig& sw = config.foot_switches[f];
    s.foot_contact[f] = DigitalInput(record, sw.digital_input) == sw.active_high;
  }
  return s;
}

plant::SensorReadings ToSensorReadings(const DataRecord& record, const GalilConfig& config,
                                       const plant::SensorParameters& host, double t_s) {
  const RecordSensors s = DecodeRecordSensors(record, config);
  plant::SensorReadings r;
  r.t_s = t_s;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    r.motor_counts[m] =
        plant::AngleToCounts(s.motor_angle_rad[m], host.motor_encoder_counts_per_rev);
  }
  r.boom_yaw_counts = plant::AngleToCounts(s.boom_yaw_rad, host.boom_encoder_counts_per_rev);
  r.boom_pitch_counts = plant::AngleToCounts(s.boom_pitch_rad, host.boom_encoder_counts_per_rev);
  r.torso_counts = plant::AngleToCounts(s.torso_pitch_rad, host.torso_encoder_counts_per_rev);
  for (std::size_t j = 0; j < s.joint_angle_rad.size(); ++j) {
    r.joint_potentiometer_adc[j] = plant::ToAdc(
        host, host.potentiometer_offset_v + host.potentiometer_v_per_rad * s.joint_angle_rad[j]);
  }
  r.foot_contact = s.foot_contact;
  return r;
}

Result<std::int64_t> UnwrapSampleNumber(std::int64_t previous_samples,
                                        std::uint16_t sample_number) {
  const std::int64_t m = kSampleNumberModulus;
  const std::int64_t previous_low = ((previous_samples % m) + m) % m;
  std::int64_t step = ((sample_number - previous_low) % m + m) % m;
  if (step >= m / 2) step -= m;
  if (step == 0) {
    return Result<std::int64_t>::Problem("record with sample number " +
                                         std::to_string(sample_number) +
                                         " repeats the previous record's (a duplicate)");
  }
  if (step < 0) {
    return Result<std::int64_t>::Problem(
        "record with sample number " + std::to_string(sample_number) + " is " +
        std::to_string(-step) + " samples behind the previous record's " +
        std::to_string(previous_low) + " (a stale or reordered record)");
  }
  return previous_samples + step;
}

double MotorRadToCounts(double motor_rad, const GalilConfig& config) {
  return motor_rad * config.motor_counts_per_rev / (2.0 * std::numbers::pi);
}

ContourFeed StartContourFeed(const DataRecord& record) {
  ContourFeed feed;
  for (std::size_t a = 0; a < feed.commanded_counts.size(); ++a) {
    feed.commanded_counts[a] = record.axes[a].reference_counts;
  }
  return feed;
}

Result<AxisCounts> NextContourSegment(const plant::MotorCommand& command, const GalilConfig& config,
                                      ContourFeed* feed) {
  AxisCounts increments{};
  ContourFeed next = *feed;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    const double setpoint_rad = command.motor_setpoint_rad[m];
    const double target = MotorRadToCounts(setpoint_rad, config);
    const std::string motor = std::string("motor ") + kMotorNames[m];
    if (!std::isfinite(target) || target < kPositionRange_counts.min ||
        target > kPositionRange_counts.max) {
      // %.6g: a message never grows with its input ("1e+300", not 301 digits).
      char shown[32];
      std::snprintf(shown, sizeof shown, "%.6g", setpoint_rad);
      return Result<AxisCounts>::Problem(
          motor + ": setpoint " + shown +
          " rad is beyond the controller's position range (+-2147483647 counts)");
    }
    const int axis = config.motor_axis[m];
    const std::int64_t rounded = std::llround(target);
    const std::int64_t increment = rounded - feed->commanded_counts[axis];
    const auto increment_counts = static_cast<double>(increment);
    if (increment_counts < kContourIncrementArg.range.min ||
        increment_counts > kContourIncrementArg.range.max) {
      return Result<AxisCounts>::Problem(motor + " (axis " + AxisLetter(axis) +
                                         "): a contour increment of " + std::to_string(increment) +
                                         " counts is outside the allowed range [-32767, 32767]");
    }
    increments[axis] = static_cast<std::int32_t>(increment);
    next.commanded_counts[axis] = rounded;
  }
  *feed = next;
  return increments;
}

Result<std::string> FormatContourSegment(const AxisCounts& increments) {
  std::array<double, kNumAxes> values{};
  for (std::size_t a = 0; a < values.size(); ++a) values[a] = increments[a];
  return FormatAxisCommand(kContourIncrementArg, values);
}

Result<std::vector<std::string>> ServoSetupCommands(const GalilConfig& config) {
  using R = Result<std::vector<std::string>>;
  const Result<std::string> tm = FormatArgument(config.sample_time_tm, kSampleTimeArg);
  if (!tm.ok()) return R::Problem(tm.problem());
  std::vector<std::string> lines = {"TM " + tm.value()};
  for (const auto& [spec, value] :
       {std::pair{&kProportionalGainArg, config.servo.kp},
        {&kDerivativeGainArg, config.servo.kd},
        {&kIntegratorGainArg, config.servo.ki},
        {&kTorqueLimitArg, config.servo.torque_limit_v},
        {&kPeakTorqueLimitArg, config.servo.peak_torque_limit_v},
        {&kErrorLimitArg, static_cast<double>(config.servo.error_limit_counts)},
        {&kOffOnErrorArg, kOffOnPositionError}}) {
    std::array<double, kNumAxes> per_axis;
    per_axis.fill(value);
    Result<std::string> line = FormatAxisCommand(*spec, per_axis);
    if (!line.ok()) return R::Problem(line.problem());
    lines.push_back(std::move(line.value()));
  }
  for (const PotentiometerConfig& p : config.potentiometers) {
    lines.push_back("AQ " + std::to_string(p.analog_input) + "," +
                    std::to_string(kAnalogRangeTenVolts));
  }
  return lines;
}

}  // namespace kurmet::galil
