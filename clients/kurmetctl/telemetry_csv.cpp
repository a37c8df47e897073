#include "clients/kurmetctl/telemetry_csv.hpp"

namespace kurmet::ctl {
namespace {

template <std::size_t N, typename Field>
void CopyRepeated(const Field& field, std::array<double, N>& out) {
  for (std::size_t i = 0; i < N && i < static_cast<std::size_t>(field.size()); ++i)
    out[i] = field[static_cast<int>(i)];
}

}  // namespace

plant::PlantSample ToPlantSample(const v1::TelemetrySample& s) {
  plant::PlantSample p;
  p.t_s = s.t_s();
  p.torso_height_m = s.torso_height_m();
  p.torso_vertical_velocity_m_s = s.torso_vertical_velocity_m_s();
  p.torso_horizontal_velocity_m_s = s.torso_horizontal_velocity_m_s();
  p.boom_yaw_rad = s.boom_yaw_rad();
  p.boom_elevation_rad = s.boom_elevation_rad();
  CopyRepeated(s.joint_angle_rad(), p.joint_angle_rad);
  CopyRepeated(s.motor_angle_rad(), p.motor_angle_rad);
  CopyRepeated(s.commanded_current_a(), p.motor_setpoint_current_a);
  CopyRepeated(s.armature_current_a(), p.armature_current_a);
  CopyRepeated(s.usea_torque_nm(), p.usea_torque_nm);
  for (int leg = 0; leg < static_cast<int>(p.foot_force_W_n.size()); ++leg) {
    for (int i = 0; i < 3; ++i) {
      const int k = 3 * leg + i;
      p.foot_force_W_n[leg][i] = k < s.foot_force_n_size() ? s.foot_force_n(k) : 0.0;
    }
  }
  for (int leg = 0; leg < static_cast<int>(p.foot_loaded.size()); ++leg) {
    p.foot_loaded[leg] = leg < s.foot_contact_size() && s.foot_contact(leg);
  }
  p.mechanical_energy_j = s.mechanical_energy_j();
  return p;
}

void WriteTelemetryCsvHeader(std::ostream& out) {
  out << "operation,motors_holding,";
  plant::WriteCsvHeader(out);
}

void WriteTelemetryCsvRow(std::ostream& out, const v1::TelemetrySample& sample) {
  out << sample.operation() << ',' << int(sample.motors_holding()) << ',';
  plant::WriteCsvRow(out, ToPlantSample(sample));
}

}  // namespace kurmet::ctl
