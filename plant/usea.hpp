// Unidirectional series-elastic actuator (Sec. 2.3.3, Eq. 2.5-2.10).
//
// The torsion spring K_s sits between the gearbox output (motor angle / n_m) and the link;
// a hardstop on the link limits the spring to one side. The hardstop is pre-loaded: at
// engagement the spring is already deflected by theta_p = tau_p / K_s. The hardstop is an
// elastomer: a stiff spring K_c with Hunt-Crossley damping lambda_c * penetration
// (Eq. 2.9-2.10, with NOTES.md's fix of Eq. 2.10's spring term). The hardstop can push but
// never pull: its torque is clamped at zero on separation, which the thesis' formula omits.
#pragma once

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

struct UseaTorques {
  double link_torque_nm = 0;      // on the link, relative to the torso (positive = CCW)
  double spring_torque_nm = 0;    // K_s part (link side)
  double hardstop_torque_nm = 0;  // K_c + lambda_c part (link side)
  double potential_energy_j = 0;  // spring + hardstop elastic energy
  double hardstop_gap_rad = 0;    // > 0 while the hardstop is engaged (root function)
};

/// The USEA parameters as the right-hand side uses them (quotients computed once per model).
struct UseaConstants {
  UseaParameters usea;
  double inverse_gear_ratio = 0;         // 1 / n_m
  double pretension_deflection_rad = 0;  // theta_p = tau_p / K_s
};

inline UseaConstants MakeUseaConstants(const UseaParameters& u, double gear_ratio) {
  return {u, 1.0 / gear_ratio, u.pretension_torque_nm / u.spring_stiffness_nm_rad};
}

/// direction = +1 for a thigh USEA (Eq. 2.9), -1 for a shank USEA (Eq. 2.10).
/// Angles are link side except motor_angle_rad / motor_rate_rad_s (motor side).
inline UseaTorques CalcUseaTorques(const UseaConstants& c, double direction, double link_angle_rad,
                                   double link_rate_rad_s, double motor_angle_rad,
                                   double motor_rate_rad_s) {
  const UseaParameters& u = c.usea;
  const double theta_p = c.pretension_deflection_rad;
  // Spring extension in the loading direction (positive = the spring pulls the link along
  // direction).
  const double extension = direction * (motor_angle_rad * c.inverse_gear_ratio - link_angle_rad);
  const double extension_rate =
      direction * (motor_rate_rad_s * c.inverse_gear_ratio - link_rate_rad_s);
  UseaTorques t;
  t.spring_torque_nm = direction * u.spring_stiffness_nm_rad * extension;
  t.potential_energy_j = 0.5 * u.spring_stiffness_nm_rad * extension * extension;
  t.hardstop_gap_rad = theta_p - extension;  // penetration of the hardstop when positive
  if (t.hardstop_gap_rad > 0.0) {
    const double penetration = t.hardstop_gap_rad;
    const double push = u.hardstop_stiffness_nm_rad * penetration +
                        u.hardstop_damping_nm_s_rad2 * penetration * (-extension_rate);
    t.hardstop_torque_nm = push > 0.0 ? -direction * push : 0.0;
    t.potential_energy_j += 0.5 * u.hardstop_stiffness_nm_rad * penetration * penetration;
  }
  t.link_torque_nm = t.spring_torque_nm + t.hardstop_torque_nm;
  return t;
}

inline UseaTorques CalcUseaTorques(const UseaParameters& u, double gear_ratio, double direction,
                                   double link_angle_rad, double link_rate_rad_s,
                                   double motor_angle_rad, double motor_rate_rad_s) {
  return CalcUseaTorques(MakeUseaConstants(u, gear_ratio), direction, link_angle_rad,
                         link_rate_rad_s, motor_angle_rad, motor_rate_rad_s);
}

/// The spring extension at which an unloaded USEA rests: pretension balanced by the hardstop.
inline double UnloadedUseaExtension(const UseaParameters& u) {
  const double theta_p = u.pretension_torque_nm / u.spring_stiffness_nm_rad;
  return u.hardstop_stiffness_nm_rad * theta_p /
         (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad);
}

/// The static spring extension that carries link_torque_nm (inverse of the static curve of
/// Fig. 2.9, damping excluded).
inline double StaticUseaExtension(const UseaParameters& u, double direction,
                                  double link_torque_nm) {
  const double loading = direction * link_torque_nm;
  if (loading >= u.pretension_torque_nm) return loading / u.spring_stiffness_nm_rad;
  const double theta_p = u.pretension_torque_nm / u.spring_stiffness_nm_rad;
  return (loading + u.hardstop_stiffness_nm_rad * theta_p) /
         (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad);
}

}  // namespace kurmet::plant
