// Joint limits (Table A.6) as stiff one-sided stops with Hunt-Crossley damping, so the
// torque is continuous at engagement and never pulls the joint into the stop.
#pragma once

namespace kurmet::plant {

struct JointLimitTorque {
  double torque_nm = 0;
  double potential_energy_j = 0;
};

inline JointLimitTorque CalcJointLimitTorque(double angle_rad, double rate_rad_s, double min_rad,
                                             double max_rad, double stiffness_nm_rad,
                                             double damping_nm_s_rad2) {
  JointLimitTorque t;
  if (angle_rad < min_rad) {
    const double pen = min_rad - angle_rad;
    const double push = stiffness_nm_rad * pen - damping_nm_s_rad2 * pen * rate_rad_s;
    t.torque_nm = push > 0.0 ? push : 0.0;
    t.potential_energy_j = 0.5 * stiffness_nm_rad * pen * pen;
  } else if (angle_rad > max_rad) {
    const double pen = angle_rad - max_rad;
    const double push = stiffness_nm_rad * pen + damping_nm_s_rad2 * pen * rate_rad_s;
    t.torque_nm = push > 0.0 ? -push : 0.0;
    t.potential_energy_j = 0.5 * stiffness_nm_rad * pen * pen;
  }
  return t;
}

}  // namespace kurmet::plant
