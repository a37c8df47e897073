#include "galil/link_interlocks.hpp"

#include <cmath>
#include <numbers>

#include "galil/amplifier_gain.hpp"
#include "galil/link_mapping.hpp"
#include "galil/number_format.hpp"

namespace kurmet::galil {
namespace {

constexpr const char* kJointNames[4] = {"right hip", "right knee", "left hip", "left knee"};

std::string Number(double value) {
  return FormatGalilNumber(value, 3);
}

}  // namespace

InterlockLimits MakeInterlockLimits(const plant::PlantParameters& host, const GalilConfig& config) {
  InterlockLimits limits;
  const double margin = config.link.joint_limit_margin_rad;
  const plant::JointLimitParameters& j = host.joint_limits;
  for (int leg = 0; leg < 2; ++leg) {
    limits.joint_min_rad[2 * leg] = j.hip_min_rad - margin;
    limits.joint_max_rad[2 * leg] = j.hip_max_rad + margin;
    limits.joint_min_rad[2 * leg + 1] = j.knee_min_rad - margin;
    limits.joint_max_rad[2 * leg + 1] = j.knee_max_rad + margin;
  }
  limits.max_motor_speed_rad_s = config.link.motor_overspeed_factor * host.supply.voltage_v /
                                 host.motor.back_emf_constant_v_s_rad;
  limits.max_current_a = host.amplifier.peak_current_a;
  limits.amplifier_a_per_v = AmplifierGainAPerV(host.amplifier);
  return limits;
}

std::string CheckInterlocks(const DataRecord& record, const GalilConfig& config,
                            const InterlockLimits& limits) {
  const RecordSensors sensors = DecodeRecordSensors(record, config);
  for (int joint = 0; joint < 4; ++joint) {
    const double angle = sensors.joint_angle_rad[joint];
    if (angle < limits.joint_min_rad[joint] || angle > limits.joint_max_rad[joint]) {
      return std::string("interlock: the ") + kJointNames[joint] + " potentiometer reads " +
             Number(angle) + " rad, beyond its hard stops [" + Number(limits.joint_min_rad[joint]) +
             ", " + Number(limits.joint_max_rad[joint]) +
             "] (link.joint_limit_margin_rad included)";
    }
  }
  const double rad_per_count = 2.0 * std::numbers::pi / config.motor_counts_per_rev;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    const AxisRecord& axis = record.axes[config.motor_axis[m]];
    const double speed = std::abs(VelocityCountsPerSecond(axis.velocity_raw)) * rad_per_count;
    if (speed > limits.max_motor_speed_rad_s) {
      return std::string("interlock: motor ") + kMotorNames[m] + " turns at " + Number(speed) +
             " rad/s, beyond " + Number(limits.max_motor_speed_rad_s) +
             " rad/s (link.motor_overspeed_factor times its no-load speed)";
    }
    const double current = std::abs(TorqueVolts(axis.torque_raw)) * limits.amplifier_a_per_v;
    if (current > limits.max_current_a) {
      return std::string("interlock: motor ") + kMotorNames[m] + " is commanded " +
             Number(current) + " A, beyond the amplifier's peak " + Number(limits.max_current_a) +
             " A (check TK)";
    }
  }
  return {};
}

}  // namespace kurmet::galil
