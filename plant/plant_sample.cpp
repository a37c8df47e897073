#include "plant/plant_sample.hpp"

#include <cmath>

namespace kurmet::plant {

bool FootOnGround(const PlantModel& model, const HybridState& hybrid, int leg) {
  const int per_foot = model.parameters.foot.contact_points;
  for (int i = 0; i < per_foot; ++i) {
    if (hybrid.contact[leg * per_foot + i].mode != ContactMode::kAir) return true;
  }
  return false;
}

TorsoObservation ObserveTorso(const PlantSimulator& sim) {
  const PlantModel& m = sim.model();
  const StateVector& y = sim.state();
  TorsoObservation o;
  o.t_s = sim.time_s();
  o.torso_height_m = TorsoHeight(m, y[kBoomElevation]);
  o.torso_vertical_velocity_m_s = m.torso_centre_radius_m * std::cos(y[kBoomElevation]) *
                                  y[state_index::kJointRate + kBoomElevation];
  o.feet_on_ground =
      FootOnGround(m, sim.hybrid(), kRightLeg) || FootOnGround(m, sim.hybrid(), kLeftLeg);
  return o;
}

PlantSample SamplePlant(const PlantSimulator& sim) {
  const PlantModel& m = sim.model();
  const StateVector& y = sim.state();
  const PlantEvaluation& e = sim.EvalForces();
  PlantSample s;
  s.t_s = sim.time_s();
  const double elevation = y[kBoomElevation];
  s.boom_yaw_rad = y[kBoomYaw];
  s.boom_elevation_rad = elevation;
  s.torso_height_m = TorsoHeight(m, elevation);
  s.torso_vertical_velocity_m_s =
      m.torso_centre_radius_m * std::cos(elevation) * y[state_index::kJointRate + kBoomElevation];
  s.torso_horizontal_velocity_m_s =
      TorsoHorizontalVelocity(m, elevation, y[state_index::kJointRate + kBoomYaw]);
  for (int j = 0; j < 4; ++j) s.joint_angle_rad[j] = y[kRightHip + j];
  for (int a = 0; a < kNumActuators; ++a) {
    s.motor_angle_rad[a] = y[state_index::kMotorAngle + a];
    s.motor_setpoint_current_a[a] = sim.input().commanded_current_a[a];
    s.armature_current_a[a] = e.armature_current_a[a];
    s.usea_torque_nm[a] = e.usea[a].link_torque_nm;
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    s.foot_force_W_n[leg] = e.foot_force_W_n[leg];
    s.foot_loaded[leg] = FootOnGround(m, sim.hybrid(), leg);
  }
  s.mechanical_energy_j = sim.Energy().total_j();
  return s;
}

void WriteCsvHeader(std::ostream& out) {
  out << "t_s,torso_height_m,torso_vertical_velocity_m_s,torso_horizontal_velocity_m_s,"
         "boom_yaw_rad,boom_elevation_rad,"
         "right_hip_rad,right_knee_rad,left_hip_rad,left_knee_rad,"
         "right_thigh_motor_rad,right_shank_motor_rad,left_thigh_motor_rad,left_shank_motor_rad,"
         "right_thigh_current_a,right_shank_current_a,left_thigh_current_a,left_shank_current_a,"
         "right_thigh_usea_torque_nm,right_shank_usea_torque_nm,left_thigh_usea_torque_nm,"
         "left_shank_usea_torque_nm,"
         "right_foot_fx_n,right_foot_fy_n,right_foot_fz_n,left_foot_fx_n,left_foot_fy_n,"
         "left_foot_fz_n,right_foot_contact,left_foot_contact,mechanical_energy_j\n";
}

void WriteCsvRow(std::ostream& out, const PlantSample& s) {
  out << s.t_s << ',' << s.torso_height_m << ',' << s.torso_vertical_velocity_m_s << ','
      << s.torso_horizontal_velocity_m_s << ',' << s.boom_yaw_rad << ',' << s.boom_elevation_rad;
  for (double v : s.joint_angle_rad) out << ',' << v;
  for (double v : s.motor_angle_rad) out << ',' << v;
  for (double v : s.armature_current_a) out << ',' << v;
  for (double v : s.usea_torque_nm) out << ',' << v;
  for (const auto& f : s.foot_force_W_n) out << ',' << f.x() << ',' << f.y() << ',' << f.z();
  out << ',' << int(s.foot_loaded[0]) << ',' << int(s.foot_loaded[1]) << ','
      << s.mechanical_energy_j << '\n';
}

}  // namespace kurmet::plant
