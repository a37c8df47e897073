#include "server/telemetry_proto.hpp"

#include <numbers>

namespace kurmet::server {

v1::TelemetrySample ToProto(const RobotSample& sample, v1::TelemetrySource source,
                            std::uint64_t samples_dropped) {
  v1::TelemetrySample out;
  out.set_t_s(sample.t_s);
  out.set_operation(sample.operation);
  out.set_source(source);
  out.set_motors_holding(sample.motors_holding);
  out.set_samples_dropped(samples_dropped);
  if (source == v1::TELEMETRY_SOURCE_GROUND_TRUTH && sample.ground_truth) {
    const plant::PlantSample& s = *sample.ground_truth;
    out.set_torso_height_m(s.torso_height_m);
    out.set_torso_vertical_velocity_m_s(s.torso_vertical_velocity_m_s);
    out.set_torso_horizontal_velocity_m_s(s.torso_horizontal_velocity_m_s);
    out.set_boom_yaw_rad(s.boom_yaw_rad);
    out.set_boom_elevation_rad(s.boom_elevation_rad);
    for (double v : s.joint_angle_rad) out.add_joint_angle_rad(v);
    for (double v : s.motor_angle_rad) out.add_motor_angle_rad(v);
    for (double v : s.motor_setpoint_current_a) out.add_commanded_current_a(v);
    for (double v : s.armature_current_a) out.add_armature_current_a(v);
    for (double v : s.usea_torque_nm) out.add_usea_torque_nm(v);
    for (const auto& f : s.foot_force_W_n) {
      for (int i = 0; i < 3; ++i) out.add_foot_force_n(f[i]);
    }
    for (bool c : s.foot_loaded) out.add_foot_contact(c);
    out.set_mechanical_energy_j(s.mechanical_energy_j);
  } else if (source == v1::TELEMETRY_SOURCE_SENSORS && sample.sensors) {
    const plant::DecodedSensors& s = sample.sensors->sensors;
    const control::TorsoEstimate& torso = sample.sensors->torso;
    out.set_torso_height_m(torso.height_m);
    out.set_torso_vertical_velocity_m_s(torso.vertical_velocity_m_s);
    out.set_torso_horizontal_velocity_m_s(torso.horizontal_velocity_m_s);
    out.set_boom_yaw_rad(s.boom_yaw_rad);
    // The boom encoder reads theta_B2, pi/2 with the boom level (App. C).
    out.set_boom_elevation_rad(s.boom_pitch_rad - std::numbers::pi / 2);
    for (double v : s.joint_angle_rad) out.add_joint_angle_rad(v);
    for (double v : s.motor_angle_rad) out.add_motor_angle_rad(v);
    for (bool c : s.foot_contact) out.add_foot_contact(c);
  }
  return out;
}

}  // namespace kurmet::server
