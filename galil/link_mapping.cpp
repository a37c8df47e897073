#include "galil/link_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "galil/number_format.hpp"
#include "plant/sensors.hpp"

namespace kurmet::galil {
namespace {

constexpr const char* kMappingMotorNames[plant::kNumMotors] = {"right_thigh", "right_shank",
                                                               "left_thigh", "left_shank"};
constexpr double kSampleNumberModulus = 65536.0;

double AuxAngle(const DataRecord& record, const AuxEncoderConfig& e) {
  return plant::CountsToAngle(record.axes[e.axis].aux_counts, e.counts_per_rev) + e.zero_rad;
}

/// The host ADC's code for volts, as the simulated robot's sensors quantise them.
std::int32_t HostAdcCode(const plant::SensorParameters& s, double volts) {
  const double full_scale = std::ldexp(1.0, s.adc_bits) - 1.0;
  const double code = std::round((volts - s.adc_min_v) / (s.adc_max_v - s.adc_min_v) * full_scale);
  return static_cast<std::int32_t>(std::clamp(code, 0.0, full_scale));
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
    r.joint_potentiometer_adc[j] = HostAdcCode(
        host, host.potentiometer_offset_v + host.potentiometer_v_per_rad * s.joint_angle_rad[j]);
  }
  r.foot_contact = s.foot_contact;
  return r;
}

std::int64_t UnwrapSampleNumber(std::int64_t previous_samples, std::uint16_t sample_number) {
  const auto modulus = static_cast<std::int64_t>(kSampleNumberModulus);
  const std::int64_t previous_low = ((previous_samples % modulus) + modulus) % modulus;
  const std::int64_t step = ((sample_number - previous_low) % modulus + modulus) % modulus;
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
    const std::string motor = std::string("motor ") + kMappingMotorNames[m];
    if (!std::isfinite(target) || target < kPositionRange_counts.min ||
        target > kPositionRange_counts.max) {
      return Result<AxisCounts>::Problem(
          motor + ": setpoint " + std::to_string(setpoint_rad) +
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
        {&kErrorLimitArg, static_cast<double>(config.servo.error_limit_counts)}}) {
    std::array<double, kNumAxes> per_axis;
    per_axis.fill(value);
    Result<std::string> line = FormatAxisCommand(*spec, per_axis);
    if (!line.ok()) return R::Problem(line.problem());
    lines.push_back(std::move(line.value()));
  }
  return lines;
}

}  // namespace kurmet::galil
