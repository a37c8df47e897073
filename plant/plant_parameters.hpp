// The KURMET plant parameters as they appear in configs/plant/kurmet.yaml.
//
// Every value is SI, the unit is in the name, and each field is listed exactly once in
// VisitParameters() below with its config key, its allowed range and the thesis table it
// comes from. The loader, the validator and the --plant-set override all walk that one list,
// so a parameter cannot be loaded without being validated.
#pragma once

#include <array>
#include <string>

#include "plant/parameter_range.hpp"

namespace kurmet::plant {

/// A 3-vector read from the config as a YAML sequence [x, y, z].

/// Inertia about a link frame's origin, in that frame (thesis Table A.3 convention).
/// The products are P_xy = ∫xy dm etc.; the inertia tensor holds their negatives. The loader
/// checks that the tensor is physically valid about the centre of mass, which also catches a
/// product with the wrong sign.
struct InertiaParam {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

struct LinkParameters {
  double mass_kg = 0;
  Vec3Param com_m{};           // centre of mass in the link frame (Table A.2)
  InertiaParam inertia_kg_m2;  // about the link frame origin (Table A.3)
};

struct BoomParameters {
  double pivot_height_m = 0;          // Table 2.1 Boom1 d; Sec. 2.2.1 (anchor 0.5 m above ground)
  double pivot_to_torso_frame_m = 0;  // Table 2.1 Torso d; NOTES.md: L = 2.08 m
  LinkParameters boom2;               // Tables A.1-A.3 "Boom2" (Boom1 is massless)
  double yaw_damping_nm_s_rad = 0;    // bearing friction; not in the thesis, 0 by default
  double pitch_damping_nm_s_rad = 0;
};

struct TorsoParameters {
  LinkParameters link;          // Tables A.1-A.3 "Torso"
  double width_m = 0;           // Sec. 2.2.1 leg separation / App. C l
  double locked_pitch_rad = 0;  // θ_torso held by the pin (Sec. 2.2.1)
};

struct LegParameters {
  double zscrew_offset_m = 0;  // Table 2.1 ZScrew d
  double hip_offset_m = 0;     // Table 2.1 thigh d = ∓0.09 from the ZScrew
  double thigh_length_m = 0;   // Sec. 2.2.1, 0.25 m (Table 2.1 prints it as d, see docs)
  double thigh_mass_kg = 0;
  Vec3Param right_thigh_com_m{};
  Vec3Param left_thigh_com_m{};
  InertiaParam thigh_inertia_kg_m2;
  double shank_length_m = 0;
  LinkParameters shank;
};

struct JointLimitParameters {
  double hip_min_rad = 0, hip_max_rad = 0;    // Table A.6
  double knee_min_rad = 0, knee_max_rad = 0;  // Table A.6; knee_min is the singularity stop
  double stiffness_nm_rad = 0;                // modelling choice (thesis silent)
  double damping_nm_s_rad2 = 0;               // Hunt-Crossley λ: damping = λ·penetration
};

struct UseaParameters {
  double spring_stiffness_nm_rad = 0;     // K_s, Table A.7
  double pretension_torque_nm = 0;        // τ_p, Table A.7
  double hardstop_stiffness_nm_rad = 0;   // K_c, Table A.7
  double hardstop_damping_nm_s_rad2 = 0;  // λ_c, Table A.7
};

struct MotorParameters {
  double torque_constant_nm_a = 0;         // k_τm, Table A.4
  double back_emf_constant_v_s_rad = 0;    // k_b, Table A.4
  double winding_resistance_ohm = 0;       // R, Table A.4
  double inertia_kg_m2 = 0;                // J_m rotor + gearbox, motor side, Table A.4
  double damping_nm_s_rad = 0;             // B_m, Table A.4 (Eq. A.2)
  double coulomb_friction_nm = 0;          // choice: from the no-load current, Table A.4 (docs)
  double coulomb_friction_band_rad_s = 0;  // choice: smoothing of its sign, motor side
};

struct GearboxParameters {
  double ratio = 0;                        // n_m, Table A.5
  double forward_efficiency = 0;           // η_f, Table A.5
  double backward_efficiency = 0;          // η_b, Table A.5 / Sec. 2.5.1
  double efficiency_band_motor_rad_s = 0;  // smoothing of Eq. 2.21 (NOTES.md), motor side
};

struct AmplifierParameters {
  double peak_current_a = 0;        // AZBDC20A8, Table A.8
  double continuous_current_a = 0;  // Table A.8
  double peak_duration_s = 0;       // Table A.8 "max. duration 2 s"
};

/// The DC supply (Table A.9): TDK-Lambda SWS600L-48 units, six in two arrays of three, each
/// array powering one leg's two amplifiers.
struct SupplyParameters {
  double voltage_v = 0;            // V_max, the output voltage
  double unit_peak_current_a = 0;  // peak output current of one unit
  double unit_peak_power_w = 0;    // peak output power of one unit
  int units_per_leg = 0;           // units in parallel on one leg's amplifiers
};

struct PositionLoopParameters {
  double servo_period_s = 0;           // Galil sample time (App. B: 10^3 Hz)
  double proportional_gain_a_rad = 0;  // commanded current per motor-side rad of error
  double derivative_gain_a_s_rad = 0;  // on the backward difference of the error
};

struct GroundParameters {
  double normal_stiffness_n_m = 0;      // K_g,n per contact point, Table A.10
  double tangential_stiffness_n_m = 0;  // K_g,t
  double normal_damping_n_s_m = 0;      // B_g,n
  double tangential_damping_n_s_m = 0;  // B_g,t
  double static_friction = 0;           // μ_s
  double kinetic_friction = 0;          // μ_k
};

struct FootParameters {
  double radius_m = 0;            // hemispherical foot radius: not in the thesis (NOTES.md)
  int contact_points = 0;         // points evenly spread on the arc (Sec. 2.3.4)
  double arc_half_angle_rad = 0;  // arc spans ±this about the shank axis
};

struct SensorParameters {
  double motor_encoder_counts_per_rev = 0;
  double boom_encoder_counts_per_rev = 0;  // boom yaw and pitch
  double torso_encoder_counts_per_rev = 0;
  double potentiometer_v_per_rad = 0;  // hip / knee potentiometers
  double potentiometer_offset_v = 0;   // output at 0 rad
  int adc_bits = 0;                    // Galil analog inputs (Sec. 2.2.2: 12 bit)
  double adc_min_v = 0, adc_max_v = 0;
  double contact_switch_threshold_n = 0;  // foot switch closes above this normal force
};

struct IntegrationParameters {
  double control_period_s = 0;  // host tick (Sec. 2.2.2: 1 ms)
};

/// Everything configs/plant/kurmet.yaml holds.
struct PlantParameters {
  double gravity_m_s2 = 0;
  BoomParameters boom;
  TorsoParameters torso;
  LegParameters legs;
  JointLimitParameters joint_limits;
  UseaParameters usea;
  MotorParameters motor;
  GearboxParameters gearbox;
  AmplifierParameters amplifier;
  SupplyParameters supply;
  PositionLoopParameters position_loop;
  GroundParameters ground;
  FootParameters foot;
  SensorParameters sensors;
  IntegrationParameters integration;
};

/// Calls v.Scalar(key, double&, Range, doc), v.Integer(key, int&, Range, doc),
/// v.Vector(key, Vec3Param&, Range, doc) for every parameter. Keys are dotted paths.
template <class Visitor>
void VisitParameters(PlantParameters& p, Visitor& v) {
  auto link = [&](const std::string& prefix, LinkParameters& l, const char* table) {
    v.Scalar(prefix + ".mass_kg", l.mass_kg, Range{1e-6, 1e3}, table);
    v.Vector(prefix + ".com_m", l.com_m, Range{-5.0, 5.0}, table);
    auto& I = l.inertia_kg_m2;
    v.Scalar(prefix + ".inertia_kg_m2.xx", I.xx, Range{0.0, 1e3}, table);
    v.Scalar(prefix + ".inertia_kg_m2.yy", I.yy, Range{0.0, 1e3}, table);
    v.Scalar(prefix + ".inertia_kg_m2.zz", I.zz, Range{0.0, 1e3}, table);
    v.Scalar(prefix + ".inertia_kg_m2.xy", I.xy, Range{-1e3, 1e3}, table);
    v.Scalar(prefix + ".inertia_kg_m2.xz", I.xz, Range{-1e3, 1e3}, table);
    v.Scalar(prefix + ".inertia_kg_m2.yz", I.yz, Range{-1e3, 1e3}, table);
  };
  v.Scalar("gravity_m_s2", p.gravity_m_s2, Range{0.0, 100.0}, "standard gravity");

  v.Scalar("boom.pivot_height_m", p.boom.pivot_height_m, Range{0.1, 5.0}, "Table 2.1");
  v.Scalar("boom.pivot_to_torso_frame_m", p.boom.pivot_to_torso_frame_m, Range{0.5, 10.0},
           "Table 2.1");
  link("boom.boom2", p.boom.boom2, "Tables A.1-A.3");
  v.Scalar("boom.yaw_damping_nm_s_rad", p.boom.yaw_damping_nm_s_rad, Range{0.0, 1e3}, "choice");
  v.Scalar("boom.pitch_damping_nm_s_rad", p.boom.pitch_damping_nm_s_rad, Range{0.0, 1e3}, "choice");

  link("torso", p.torso.link, "Tables A.1-A.3");
  v.Scalar("torso.width_m", p.torso.width_m, Range{0.0, 1.0}, "Sec. 2.2.1");
  v.Scalar("torso.locked_pitch_rad", p.torso.locked_pitch_rad, Range{-3.2, 3.2}, "Sec. 2.2.1");

  auto& L = p.legs;
  v.Scalar("legs.zscrew_offset_m", L.zscrew_offset_m, Range{-1.0, 1.0}, "Table 2.1");
  v.Scalar("legs.hip_offset_m", L.hip_offset_m, Range{0.0, 1.0}, "Table 2.1");
  v.Scalar("legs.thigh_length_m", L.thigh_length_m, Range{0.05, 1.0}, "Sec. 2.2.1");
  v.Scalar("legs.thigh_mass_kg", L.thigh_mass_kg, Range{1e-6, 100.0}, "Table A.1");
  v.Vector("legs.right_thigh_com_m", L.right_thigh_com_m, Range{-1.0, 1.0}, "Table A.2");
  v.Vector("legs.left_thigh_com_m", L.left_thigh_com_m, Range{-1.0, 1.0}, "Table A.2");
  auto& T = L.thigh_inertia_kg_m2;
  v.Scalar("legs.thigh_inertia_kg_m2.xx", T.xx, Range{0.0, 10.0}, "Table A.3");
  v.Scalar("legs.thigh_inertia_kg_m2.yy", T.yy, Range{0.0, 10.0}, "Table A.3");
  v.Scalar("legs.thigh_inertia_kg_m2.zz", T.zz, Range{0.0, 10.0}, "Table A.3");
  v.Scalar("legs.thigh_inertia_kg_m2.xy", T.xy, Range{-10.0, 10.0}, "Table A.3");
  v.Scalar("legs.thigh_inertia_kg_m2.xz", T.xz, Range{-10.0, 10.0}, "Table A.3");
  v.Scalar("legs.thigh_inertia_kg_m2.yz", T.yz, Range{-10.0, 10.0}, "Table A.3");
  v.Scalar("legs.shank_length_m", L.shank_length_m, Range{0.05, 1.0}, "Sec. 2.2.1");
  link("legs.shank", L.shank, "Tables A.1-A.3");

  auto& J = p.joint_limits;
  v.Scalar("joint_limits.hip_min_rad", J.hip_min_rad, Range{-3.2, 0.0}, "Table A.6");
  v.Scalar("joint_limits.hip_max_rad", J.hip_max_rad, Range{0.0, 3.2}, "Table A.6");
  v.Scalar("joint_limits.knee_min_rad", J.knee_min_rad, Range{-1.0, 1.0}, "Table A.6");
  v.Scalar("joint_limits.knee_max_rad", J.knee_max_rad, Range{0.0, 3.2}, "Table A.6");
  v.Scalar("joint_limits.stiffness_nm_rad", J.stiffness_nm_rad, Range{1.0, 1e6}, "choice");
  v.Scalar("joint_limits.damping_nm_s_rad2", J.damping_nm_s_rad2, Range{0.0, 1e6}, "choice");

  auto& U = p.usea;
  v.Scalar("usea.spring_stiffness_nm_rad", U.spring_stiffness_nm_rad, Range{0.1, 1e4}, "A.7");
  v.Scalar("usea.pretension_torque_nm", U.pretension_torque_nm, Range{0.0, 100.0}, "A.7");
  v.Scalar("usea.hardstop_stiffness_nm_rad", U.hardstop_stiffness_nm_rad, Range{0.1, 1e6}, "A.7");
  v.Scalar("usea.hardstop_damping_nm_s_rad2", U.hardstop_damping_nm_s_rad2, Range{0.0, 1e6}, "A.7");

  auto& M = p.motor;
  v.Scalar("motor.torque_constant_nm_a", M.torque_constant_nm_a, Range{1e-4, 10.0}, "A.4");
  v.Scalar("motor.back_emf_constant_v_s_rad", M.back_emf_constant_v_s_rad, Range{0.0, 10.0}, "A.4");
  v.Scalar("motor.winding_resistance_ohm", M.winding_resistance_ohm, Range{1e-3, 1e3}, "A.4");
  v.Scalar("motor.inertia_kg_m2", M.inertia_kg_m2, Range{1e-9, 1.0}, "A.4");
  v.Scalar("motor.damping_nm_s_rad", M.damping_nm_s_rad, Range{0.0, 1.0}, "A.4");
  v.Scalar("motor.coulomb_friction_nm", M.coulomb_friction_nm, Range{0.0, 1.0}, "choice");
  v.Scalar("motor.coulomb_friction_band_rad_s", M.coulomb_friction_band_rad_s, Range{1e-6, 1e3},
           "choice");

  auto& G = p.gearbox;
  v.Scalar("gearbox.ratio", G.ratio, Range{1.0, 1e4}, "A.5");
  v.Scalar("gearbox.forward_efficiency", G.forward_efficiency, Range{0.05, 1.0}, "A.5");
  v.Scalar("gearbox.backward_efficiency", G.backward_efficiency, Range{0.05, 1.0}, "A.5");
  v.Scalar("gearbox.efficiency_band_motor_rad_s", G.efficiency_band_motor_rad_s, Range{1e-6, 1e3},
           "choice");

  auto& A = p.amplifier;
  v.Scalar("amplifier.peak_current_a", A.peak_current_a, Range{0.1, 1000.0}, "A.8");
  v.Scalar("amplifier.continuous_current_a", A.continuous_current_a, Range{0.1, 1000.0}, "A.8");
  v.Scalar("amplifier.peak_duration_s", A.peak_duration_s, Range{0.0, 3600.0}, "A.8");
  auto& Su = p.supply;
  v.Scalar("supply.voltage_v", Su.voltage_v, Range{1.0, 1000.0}, "A.9");
  v.Scalar("supply.unit_peak_current_a", Su.unit_peak_current_a, Range{0.1, 1e4}, "A.9");
  v.Scalar("supply.unit_peak_power_w", Su.unit_peak_power_w, Range{1.0, 1e6}, "A.9");
  v.Integer("supply.units_per_leg", Su.units_per_leg, Range{1, 100}, "A.9");

  auto& P = p.position_loop;
  v.Scalar("position_loop.servo_period_s", P.servo_period_s, Range{1e-5, 0.1}, "App. B");
  v.Scalar("position_loop.proportional_gain_a_rad", P.proportional_gain_a_rad, Range{0.0, 1e4},
           "choice");
  v.Scalar("position_loop.derivative_gain_a_s_rad", P.derivative_gain_a_s_rad, Range{0.0, 1e2},
           "choice");

  auto& Gr = p.ground;
  v.Scalar("ground.normal_stiffness_n_m", Gr.normal_stiffness_n_m, Range{1.0, 1e8}, "A.10");
  v.Scalar("ground.tangential_stiffness_n_m", Gr.tangential_stiffness_n_m, Range{1.0, 1e8}, "A.10");
  v.Scalar("ground.normal_damping_n_s_m", Gr.normal_damping_n_s_m, Range{0.0, 1e6}, "A.10");
  v.Scalar("ground.tangential_damping_n_s_m", Gr.tangential_damping_n_s_m, Range{0.0, 1e6}, "A.10");
  v.Scalar("ground.static_friction", Gr.static_friction, Range{0.0, 20.0}, "A.10");
  v.Scalar("ground.kinetic_friction", Gr.kinetic_friction, Range{0.0, 20.0}, "A.10");

  auto& F = p.foot;
  v.Scalar("foot.radius_m", F.radius_m, Range{0.0, 0.2}, "choice");
  v.Integer("foot.contact_points", F.contact_points, Range{1, 31}, "Sec. 2.3.4");
  v.Scalar("foot.arc_half_angle_rad", F.arc_half_angle_rad, Range{0.0, 1.5707963267948966},
           "choice");

  auto& S = p.sensors;
  v.Scalar("sensors.motor_encoder_counts_per_rev", S.motor_encoder_counts_per_rev, Range{1.0, 1e9},
           "choice");
  v.Scalar("sensors.boom_encoder_counts_per_rev", S.boom_encoder_counts_per_rev, Range{1.0, 1e9},
           "choice");
  v.Scalar("sensors.torso_encoder_counts_per_rev", S.torso_encoder_counts_per_rev, Range{1.0, 1e9},
           "choice");
  v.Scalar("sensors.potentiometer_v_per_rad", S.potentiometer_v_per_rad, Range{1e-3, 100.0},
           "choice");
  v.Scalar("sensors.potentiometer_offset_v", S.potentiometer_offset_v, Range{-100.0, 100.0},
           "choice");
  v.Integer("sensors.adc_bits", S.adc_bits, Range{8, 24}, "Sec. 2.2.2");
  v.Scalar("sensors.adc_min_v", S.adc_min_v, Range{-100.0, 0.0}, "choice");
  v.Scalar("sensors.adc_max_v", S.adc_max_v, Range{0.0, 100.0}, "choice");
  v.Scalar("sensors.contact_switch_threshold_n", S.contact_switch_threshold_n, Range{0.0, 1e4},
           "choice");

  v.Scalar("integration.control_period_s", p.integration.control_period_s, Range{1e-5, 0.1},
           "Sec. 2.2.2");
}

}  // namespace kurmet::plant
