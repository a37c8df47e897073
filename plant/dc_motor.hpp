// Brushless DC motor behind a current-controlled amplifier and a voltage-limited supply
// (Eq. 2.11-2.20). The amplifier makes the armature current follow the command unless the
// supply cannot provide the voltage i_c R + k_b omega (Eq. 2.15); then the current is what
// the supply voltage minus the back-EMF can drive (Eq. 2.16-2.17). Winding inductance
// (0.065 mH, tau_e = L/R = 0.17 ms) is below the 1 ms tick and is left out.
#pragma once

#include <algorithm>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

/// The motor and supply parameters as the right-hand side uses them (reciprocals computed
/// once per model).
struct MotorConstants {
  double supply_voltage_v = 0;
  double back_emf_constant_v_s_rad = 0;
  double inverse_resistance_s = 0;  // 1 / R (siemens)
  double torque_constant_nm_a = 0;
  double damping_nm_s_rad = 0;
  double inverse_inertia_kg_m2 = 0;  // 1 / J_m, in 1/(kg m^2)
};

inline MotorConstants MakeMotorConstants(const MotorParameters& m, const SupplyParameters& s) {
  return {s.voltage_v,
          m.back_emf_constant_v_s_rad,
          1.0 / m.winding_resistance_ohm,
          m.torque_constant_nm_a,
          m.damping_nm_s_rad,
          1.0 / m.inertia_kg_m2};
}

/// Armature current given the commanded current and the motor rate (motor side).
inline double ArmatureCurrent(const MotorConstants& m, double commanded_current_a,
                              double motor_rate_rad_s) {
  const double back_emf_v = m.back_emf_constant_v_s_rad * motor_rate_rad_s;
  const double max_a = (m.supply_voltage_v - back_emf_v) * m.inverse_resistance_s;
  const double min_a = (-m.supply_voltage_v - back_emf_v) * m.inverse_resistance_s;
  return std::clamp(commanded_current_a, min_a, max_a);
}

/// Motor acceleration (Eq. 2.13): J_m theta_m'' = k_t i_a - B_m theta_m' - tau_gearbox.
inline double MotorAcceleration(const MotorConstants& m, double armature_current_a,
                                double motor_rate_rad_s, double gearbox_input_torque_nm) {
  return (m.torque_constant_nm_a * armature_current_a - m.damping_nm_s_rad * motor_rate_rad_s -
          gearbox_input_torque_nm) *
         m.inverse_inertia_kg_m2;
}

inline double ArmatureCurrent(const MotorParameters& m, const SupplyParameters& s,
                              double commanded_current_a, double motor_rate_rad_s) {
  return ArmatureCurrent(MakeMotorConstants(m, s), commanded_current_a, motor_rate_rad_s);
}
inline double MotorAcceleration(const MotorParameters& m, double armature_current_a,
                                double motor_rate_rad_s, double gearbox_input_torque_nm) {
  return MotorAcceleration(MakeMotorConstants(m, SupplyParameters{}), armature_current_a,
                           motor_rate_rad_s, gearbox_input_torque_nm);
}

}  // namespace kurmet::plant
