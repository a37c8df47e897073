// Brushless DC motor behind a current-controlled amplifier and a limited supply
// (Eq. 2.11-2.20, Table A.9).
//
// Voltage: the amplifier makes the armature current follow the command unless the supply
// cannot provide the voltage i_c R + k_b omega (Eq. 2.15); then the current is what the
// supply voltage minus the back-EMF can drive (Eq. 2.16-2.17). Winding inductance
// (0.065 mH, tau_e = L/R = 0.17 ms) is below the 1 ms tick and is left out.
//
// Current and power (Table A.9): each leg's two amplifiers hang on one array of
// units_per_leg SWS600L-48 units, which together deliver at most units_per_leg times the
// unit's peak current and peak power. With lossless amplifiers a motor takes the electrical
// power i_a (i_a R + k_b omega) (current times terminal voltage, Eq. 2.11), and the supply
// current is the leg's power over the supply voltage, so the current limit is the power
// limit V I_peak: at 48 V both give 624 W per unit, 1872 W per leg. A regenerating motor
// (negative power) counts as zero draw: these supplies cannot absorb power, and whether the
// other amplifier on the array could use it depends on wiring the thesis does not give, so
// it is credited to neither (what happens to the bus voltage then is not modelled). When the
// leg would draw more than its limit, both of its armature currents are scaled by one factor
// s < 1, solved so that the draw equals the limit: this keeps the ratio of the two torques
// the controller asked for (the direction in which the leg pushes) and is continuous in the
// state; a sagging bus voltage fed back into Eq. 2.15, which would starve the faster motor
// first, needs the amplifiers' behaviour under sag, which the thesis does not give. The
// ratings are peak values; they are applied at every instant, without a duration.
//
// Friction: Eq. 2.13 has the viscous B_m. The no-load current (Table A.4: 0.422 A at
// 16500 rpm) also gives a Coulomb part, k_t 0.422 A - B_m w_0 = 0.01165 - 0.00605 =
// 0.0056 N m; it is a parameter, 0 by default because the thesis' model and its
// calibration have none (docs/ARCHITECTURE.md section 5). Its sign is smoothed over a band
// of motor speed with the algebraic sigmoid the gearbox uses, so the right-hand side stays
// smooth through standstill; the smoothed torque always opposes the motion.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

/// The motor and supply parameters as the right-hand side uses them (reciprocals computed
/// once per model).
struct MotorConstants {
  double supply_voltage_v = 0;
  double back_emf_constant_v_s_rad = 0;
  double resistance_ohm = 0;
  double inverse_resistance_s = 0;  // 1 / R (siemens)
  double torque_constant_nm_a = 0;
  double damping_nm_s_rad = 0;
  double inverse_inertia_kg_m2 = 0;  // 1 / J_m, in 1/(kg m^2)
  double coulomb_friction_nm = 0;
  double inverse_coulomb_band_s_rad = 0;  // 1 / coulomb_friction_band_rad_s
  // units_per_leg * min(unit peak power, V * unit peak current)
  double leg_supply_power_limit_w = 0;
  // leg_supply_power_limit_w / V: legs whose currents sum to at most this in magnitude draw
  // at most the limit (no terminal voltage exceeds V)
  double leg_supply_current_bound_a = 0;
};

inline MotorConstants MakeMotorConstants(const MotorParameters& m, const SupplyParameters& s) {
  const double leg_limit_w =
      s.units_per_leg * std::min(s.unit_peak_power_w, s.voltage_v * s.unit_peak_current_a);
  return {s.voltage_v,
          m.back_emf_constant_v_s_rad,
          m.winding_resistance_ohm,
          1.0 / m.winding_resistance_ohm,
          m.torque_constant_nm_a,
          m.damping_nm_s_rad,
          1.0 / m.inertia_kg_m2,
          m.coulomb_friction_nm,
          1.0 / m.coulomb_friction_band_rad_s,
          leg_limit_w,
          leg_limit_w / s.voltage_v};
}

/// Armature current given the commanded current and the motor rate (motor side).
inline double ArmatureCurrent(const MotorConstants& m, double commanded_current_a,
                              double motor_rate_rad_s) {
  const double back_emf_v = m.back_emf_constant_v_s_rad * motor_rate_rad_s;
  const double max_a = (m.supply_voltage_v - back_emf_v) * m.inverse_resistance_s;
  const double min_a = (-m.supply_voltage_v - back_emf_v) * m.inverse_resistance_s;
  return std::clamp(commanded_current_a, min_a, max_a);
}

/// The power one leg's supply gives its two motors with these armature currents and rates:
/// the sum of i_a (i_a R + k_b omega), a regenerating motor counting as zero.
inline double LegSupplyPower(const MotorConstants& m, const std::array<double, 2>& current_a,
                             const std::array<double, 2>& motor_rate_rad_s) {
  double draw_w = 0;
  for (int k = 0; k < 2; ++k) {
    const double i = current_a[k];
    const double power =
        i * (i * m.resistance_ohm + m.back_emf_constant_v_s_rad * motor_rate_rad_s[k]);
    draw_w += power > 0.0 ? power : 0.0;
  }
  return draw_w;
}

/// The common factor s in (0, 1] for the armature currents of one leg's two motors that
/// brings the leg's draw within its supply limit: 1 if LegSupplyPower is within it, else the
/// s at which it equals the limit. The draw of s i is a sum of s^2 i^2 R + s i k_b omega
/// over the motors that still draw at s, a quadratic per set of drawing motors; the draw
/// grows with s, so the root of the quadratic of the motors drawing at s = 1 is the answer
/// unless a motor stops drawing there (a braking one), in which case it is dropped and the
/// root taken again.
inline double LegSupplyScale(const MotorConstants& m, const std::array<double, 2>& current_a,
                             const std::array<double, 2>& motor_rate_rad_s) {
  const double limit_w = m.leg_supply_power_limit_w;
  std::array<double, 2> a{}, b{};  // the draw of motor k at s is s (a_k s + b_k)
  std::array<bool, 2> drawing{};
  double draw_w = 0;  // LegSupplyPower, from the same terms
  for (int k = 0; k < 2; ++k) {
    a[k] = current_a[k] * current_a[k] * m.resistance_ohm;
    b[k] = current_a[k] * m.back_emf_constant_v_s_rad * motor_rate_rad_s[k];
    drawing[k] = a[k] + b[k] > 0.0;
    if (drawing[k]) draw_w += a[k] + b[k];
  }
  if (draw_w <= limit_w) return 1.0;
  double s = 1.0;
  for (int round = 0; round < 2; ++round) {
    double A = 0, B = 0;
    for (int k = 0; k < 2; ++k) {
      if (drawing[k]) {
        A += a[k];
        B += b[k];
      }
    }
    // The positive root of A s^2 + B s = limit, in the form without cancellation.
    const double root = std::sqrt(B * B + 4.0 * A * limit_w);
    s = B >= 0.0 ? 2.0 * limit_w / (B + root) : (root - B) / (2.0 * A);
    bool dropped = false;
    for (int k = 0; k < 2; ++k) {
      if (drawing[k] && a[k] * s + b[k] <= 0.0) {
        drawing[k] = false;
        dropped = true;
      }
    }
    if (!dropped) break;
  }
  return s;
}

/// The motor's Coulomb friction torque, smoothed: tau_c u with u = x / sqrt(1 + x^2),
/// x = motor rate / band (odd, |u| < 1, within 0.5 % of 1 beyond ten bands).
inline double MotorFrictionTorque(const MotorConstants& m, double motor_rate_rad_s) {
  const double x = motor_rate_rad_s * m.inverse_coulomb_band_s_rad;
  return m.coulomb_friction_nm * x / std::sqrt(1.0 + x * x);
}

/// Motor acceleration (Eq. 2.13 with the Coulomb friction):
/// J_m theta_m'' = k_t i_a - B_m theta_m' - tau_c u(theta_m') - tau_gearbox.
/// Without friction (the default) the expression is Eq. 2.13's alone.
inline double MotorAcceleration(const MotorConstants& m, double armature_current_a,
                                double motor_rate_rad_s, double gearbox_input_torque_nm) {
  const double drive_nm = m.torque_constant_nm_a * armature_current_a -
                          m.damping_nm_s_rad * motor_rate_rad_s - gearbox_input_torque_nm;
  if (m.coulomb_friction_nm == 0.0) return drive_nm * m.inverse_inertia_kg_m2;
  return (drive_nm - MotorFrictionTorque(m, motor_rate_rad_s)) * m.inverse_inertia_kg_m2;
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
