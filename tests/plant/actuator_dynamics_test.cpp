// T6, T7, T8 (physics.md §5): actuator dynamics inside the full simulator against closed-form
// solutions: hardstop bounces, motor spin-up at the voltage limit, the amplifier current limit,
// and sampled-data (zero-order-hold) exactness of the motor + spring subsystem.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::HandTensor;
using test::HermiteZeroCrossing;
using test::LoadModel;
using test::RestState;

// Event times from tick samples by cubic Hermite interpolation: error ~ dt^4 w^4 A / (384 v),
// i.e. ~1e-8 s for the 180 rad/s hardstop mode; 1e-5 of a ~20 ms contact.
constexpr double kBounceDurationRelTol = 1e-5;
// Rebound speed: energy conserved to the reference tolerance (undamped stops).
constexpr double kReboundRelTol = 1e-6;
// ZOH exactness: the reference integrator (rtol 1e-10) over a few hundred ticks, against the
// matrix exponential (round-off ~1e-15).
constexpr double kZohRelTol = 1e-8;
// The same with the production integrator (RK4 at 1 ms): local error (w h)^5 / 120 with
// w = 20 rad/s, i.e. ~3e-11 per tick.
constexpr double kZohDefaultRelTol = 1e-7;

HybridState AllLockedBut(const PlantModel& model, std::initializer_list<int> free) {
  HybridState h = InitialHybridState(model);
  for (int j = 0; j < kNumJoints; ++j) h.joint_locked[j] = true;
  for (int j : free) h.joint_locked[j] = false;
  return h;
}

/// USEA spring extension in the loading direction (Eq. 2.9/2.10 notation: direction times
/// theta_m / n - theta_link) and its rate, for the right shank.
struct Extension {
  double u, rate;
};
Extension RightShankExtension(const PlantModel& m, const StateVector& y) {
  const double n = m.parameters.gearbox.ratio, d = -1.0;
  const double link = y[kRightHip] + y[kRightKnee];
  const double link_rate =
      y[state_index::kJointRate + kRightHip] + y[state_index::kJointRate + kRightKnee];
  return {d * (y[state_index::kMotorAngle + kRightShank] / n - link),
          d * (y[state_index::kMotorRate + kRightShank] / n - link_rate)};
}

TEST(ActuatorDynamics, UseaHardstopBounceOfTheShank) {
  // Gravity off, lossless drive, undamped elastomer; only the right knee and its motor move.
  // Link (I_L, about the knee) and motor (n^2 J_m at the link) are two bodies on the USEA;
  // their relative coordinate u obeys I_r u'' = -K_s u outside the hardstop and
  // I_r u'' = -((K_s + K_c) u - K_c theta_p) while u < theta_p (engaged).
  const auto model =
      LoadModel({"gravity_m_s2=0", "gearbox.forward_efficiency=1", "gearbox.backward_efficiency=1",
                 "motor.damping_nm_s_rad=0", "usea.hardstop_damping_nm_s_rad2=0"});
  const auto& p = model->parameters;
  const double n = p.gearbox.ratio;
  const double Ks = p.usea.spring_stiffness_nm_rad, Kc = p.usea.hardstop_stiffness_nm_rad;
  const double theta_p = p.usea.pretension_torque_nm / Ks;
  const double I_L = HandTensor(p.legs.shank.inertia_kg_m2)(2, 2);  // about the knee axis z
  const double I_m = n * n * p.motor.inertia_kg_m2;
  const double I_r = I_L * I_m / (I_L + I_m);

  // Start in the spring region 10 mrad above engagement, closing at 2 rad/s.
  const double u0 = theta_p + 0.01, v0 = 2.0;
  const double v_impact = std::sqrt(v0 * v0 + Ks / I_r * (u0 * u0 - theta_p * theta_p));
  const double w_c = std::sqrt((Ks + Kc) / I_r);
  const double d = theta_p - Kc * theta_p / (Ks + Kc);  // engagement above the engaged centre
  const double A = std::hypot(d, v_impact / w_c);
  const double expected_duration = (2.0 * std::numbers::pi - 2.0 * std::acos(d / A)) / w_c;
  // (Half a period, pi / w_c, if the engaged centre were at the engagement point.)
  ASSERT_GT(expected_duration, std::numbers::pi / w_c);

  StateVector y = RestState(*model, 0.0, 0.2, {0.0, 0.5, 0.0, 0.5});
  const double link = 0.5;                       // theta_s = hip + knee
  MotorAngle(y, kRightShank) = n * (link - u0);  // u = -(theta_m / n - theta_s)
  MotorRate(y, kRightShank) = n * v0;            // u' = -theta_m' / n = -v0
  PlantSimulator sim(model, NamedIntegrator("reference"), y, AllLockedBut(*model, {kRightKnee}));
  const double dt = p.integration.control_period_s;
  // gap = theta_p - u > 0 while engaged.
  Extension e = RightShankExtension(*model, sim.state());
  double t_in = NAN, t_out = NAN, rebound = NAN;
  for (int k = 0; k < 200 && std::isnan(t_out); ++k) {
    const double t0 = sim.time_s(), g0 = theta_p - e.u, gd0 = -e.rate;
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
    e = RightShankExtension(*model, sim.state());
    const double g1 = theta_p - e.u, gd1 = -e.rate;
    if (g0 <= 0.0 && g1 > 0.0) t_in = HermiteZeroCrossing(t0, dt, g0, gd0, g1, gd1);
    if (!std::isnan(t_in) && g0 > 0.0 && g1 <= 0.0) {
      t_out = HermiteZeroCrossing(t0, dt, g0, gd0, g1, gd1);
      rebound = e.rate;
    }
  }
  ASSERT_FALSE(std::isnan(t_in) || std::isnan(t_out)) << "no complete bounce";
  EXPECT_NEAR(t_out - t_in, expected_duration, kBounceDurationRelTol * expected_duration);
  // Elastic: the relative speed just after separation, back in the spring region, follows
  // from the spring-region energy at the tick after separation.
  const double u_now = e.u;
  const double expected_rate =
      std::sqrt(v_impact * v_impact - Ks / I_r * (u_now * u_now - theta_p * theta_p));
  EXPECT_NEAR(rebound, expected_rate, kReboundRelTol * v_impact);
}

TEST(ActuatorDynamics, KneeJointLimitBounceLastsHalfAPeriod) {
  // The knee hits its singularity stop (Table A.6, knee_min = 0) with gravity off and an
  // undamped stop: contact lasts pi sqrt(I_L / K_lim). The USEA is made negligible (K_s = K_c
  // = 0.1 N m/rad, no pretension): its 0.2 N m/rad against the stop's stiffness shifts the half
  // period by at most 1e-4.
  const auto model =
      LoadModel({"gravity_m_s2=0", "joint_limits.damping_nm_s_rad2=0",
                 "usea.spring_stiffness_nm_rad=0.1", "usea.hardstop_stiffness_nm_rad=0.1",
                 "usea.pretension_torque_nm=0", "usea.hardstop_damping_nm_s_rad2=0",
                 "gearbox.forward_efficiency=1", "gearbox.backward_efficiency=1"});
  constexpr double kWeakUseaRelTol = 2e-4;  // (K_s + K_c) / K_lim = 2e-4 bounds the shift
  const auto& p = model->parameters;
  const double n = p.gearbox.ratio;
  const double I_L = HandTensor(p.legs.shank.inertia_kg_m2)(2, 2);
  const double K = p.joint_limits.stiffness_nm_rad;
  const double expected = std::numbers::pi * std::sqrt(I_L / K);
  const double w0 = 1.0;  // rad/s into the stop

  // Knee 0.5 mrad from the stop; the USEA at zero extension with its motor at rest, so its
  // extension never exceeds the link's travel (a few mrad, like the stop's penetration).
  StateVector y = RestState(*model, 0.0, 0.2, {0.0, 0.0005, 0.0, 0.5});
  JointRate(y, kRightKnee) = -w0;
  MotorAngle(y, kRightShank) = n * 0.0005;
  PlantSimulator sim(model, NamedIntegrator("reference"), y, AllLockedBut(*model, {kRightKnee}));
  const double dt = p.integration.control_period_s;
  double t_in = NAN, t_out = NAN, rebound = NAN;
  for (int k = 0; k < 100 && std::isnan(t_out); ++k) {
    const double t0 = sim.time_s(), x0 = sim.state()[kRightKnee],
                 v0 = sim.state()[state_index::kJointRate + kRightKnee];
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
    const double x1 = sim.state()[kRightKnee],
                 v1 = sim.state()[state_index::kJointRate + kRightKnee];
    if (x0 >= 0.0 && x1 < 0.0) t_in = HermiteZeroCrossing(t0, dt, x0, v0, x1, v1);
    if (!std::isnan(t_in) && x0 < 0.0 && x1 >= 0.0) {
      t_out = HermiteZeroCrossing(t0, dt, x0, v0, x1, v1);
      rebound = v1;
    }
  }
  ASSERT_FALSE(std::isnan(t_in) || std::isnan(t_out)) << "no complete bounce";
  EXPECT_NEAR(t_out - t_in, expected, kWeakUseaRelTol * expected);
  EXPECT_NEAR(rebound, w0, kWeakUseaRelTol * w0);
}

TEST(ActuatorDynamics, MotorSpinUpAtTheVoltageLimit) {
  // Link locked, USEA made negligible: with the command far above what the supply can drive,
  // i_a = (V - k_b w) / R and J w' = k (V - k w) / R - B w (Eq. 2.18), so
  // w(t) = w_nl (1 - exp(-t / tau)), tau = J / (B + k^2 / R), w_nl = k V / (R B + k^2).
  // The supply's power limit is lifted: from standstill V / R = 124 A would take 6 kW.
  const auto model = LoadModel({"usea.spring_stiffness_nm_rad=0.1",
                                "usea.hardstop_stiffness_nm_rad=0.1", "usea.pretension_torque_nm=0",
                                "gearbox.forward_efficiency=1", "gearbox.backward_efficiency=1",
                                "supply.unit_peak_current_a=1e4", "supply.unit_peak_power_w=1e6"});
  const auto& p = model->parameters;
  const auto& m = p.motor;
  const double k = m.torque_constant_nm_a, R = m.winding_resistance_ohm, V = p.supply.voltage_v;
  ASSERT_EQ(m.back_emf_constant_v_s_rad, k);  // k_b = k_tau in SI units (Table A.4)
  const double tau = m.inertia_kg_m2 / (m.damping_nm_s_rad + k * k / R);
  const double w_nl = k * V / (R * m.damping_nm_s_rad + k * k);
  EXPECT_NEAR(tau, 2.4e-3, 0.05e-3);       // physics.md: 2.40 ms
  EXPECT_NEAR(w_nl, V / k, 0.01 * V / k);  // ~ V / k: B_m is tiny next to k^2 / R

  StateVector y = RestState(*model, 0.0, 0.2);
  const double n = p.gearbox.ratio;
  MotorAngle(y, kRightThigh) = n * (0.0 + 0.001);  // spring region, 1 mrad extension
  PlantSimulator sim(model, NamedIntegrator("reference"), y, AllLockedBut(*model, {}));
  const int ticks = 20;
  // Bound on the weak spring's effect: its load at the largest extension reached, relative to
  // the drive torque k V / R, times w_nl.
  const double max_extension = 0.001 + w_nl * ticks * 1e-3 / n;
  const double spring_tol =
      2.0 * p.usea.spring_stiffness_nm_rad * max_extension / n / (k * V / R) * w_nl;
  for (int i = 1; i <= ticks; ++i) {
    ASSERT_TRUE(sim.TickWithCurrents({1e4, 0, 0, 0}).ok());
    const double t = sim.time_s();
    const double w = sim.state()[state_index::kMotorRate + kRightThigh];
    EXPECT_NEAR(w, w_nl * (1.0 - std::exp(-t / tau)), spring_tol + 1e-6) << "t = " << t;
    EXPECT_NEAR(sim.EvalAccelerations().armature_current_a[kRightThigh], (V - k * w) / R, 1e-9);
  }
  // After 8 time constants the motor runs at its no-load speed (Table A.4: 16500 rpm at 48 V
  // with the no-load current; ours has no friction current, hence slightly faster).
  EXPECT_NEAR(sim.state()[state_index::kMotorRate + kRightThigh], w_nl, 1e-3 * w_nl);
  EXPECT_GT(w_nl, 16500 * 2 * std::numbers::pi / 60);
}

TEST(ActuatorDynamics, StallTorqueIsLimitedByTheAmplifierCurrent) {
  // At standstill the supply could drive V / R = 124 A (stall torque k V / R = 3.4 N m, Table
  // A.4 says 0.43 N m at nominal); the AZBDC20A8 gives 20 A, so the servo delivers k * 20 A,
  // and after its 2 s the continuous 12 A.
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const StateVector y = RestState(*model, 0.0, 0.2);
  PlantSimulator sim(model, NamedIntegrator("default"), y, AllLockedBut(*model, {}));
  std::array<double, kNumActuators> set{};
  for (int a = 0; a < kNumActuators; ++a) set[a] = y[state_index::kMotorAngle + a];
  set[kRightThigh] += 1e4;  // far away: the PD saturates
  ASSERT_TRUE(sim.Tick(set).ok());
  EXPECT_EQ(sim.input().commanded_current_a[kRightThigh], p.amplifier.peak_current_a);
  const PlantEvaluation& e = sim.EvalAccelerations();
  EXPECT_EQ(e.armature_current_a[kRightThigh], p.amplifier.peak_current_a);
  const double w = sim.state()[state_index::kMotorRate + kRightThigh];
  ASSERT_LT(
      p.amplifier.peak_current_a,
      (p.supply.voltage_v - p.motor.back_emf_constant_v_s_rad * w) / p.motor.winding_resistance_ohm)
      << "set-up: the supply must not limit the current within the first tick";
  // From rest under the 20 A the rotor (link locked) spins up at k i / J_m (Eq. 2.13), slowed
  // only by B_m w and by the USEA it winds up. The thigh motor starts where its spring rests on
  // the pretensioned hardstop, pressed in by tau_p / (K_s + K_c); turning it by theta
  // (link side) stretches the spring and unloads the hardstop, (K_s + K_c) theta, and the
  // hardstop's damper adds lambda_c * penetration * theta' while it stays engaged (Eq. 2.9),
  // all at most 1 / eta_f larger at the motor (Eq. 2.21). Those loads at their largest over the
  // tick bound how far short of k i t / J_m the speed falls.
  const double k = p.motor.torque_constant_nm_a, J = p.motor.inertia_kg_m2;
  const double t = p.integration.control_period_s, n = p.gearbox.ratio;
  const auto& u = p.usea;
  const double drive_nm = k * p.amplifier.peak_current_a;
  const double w_free = drive_nm * t / J;
  const double turned_link_rad = 0.5 * w_free * t / n;
  const double penetration_rad =  // theta_p K_s / (K_s + K_c)
      u.pretension_torque_nm / (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad);
  const double link_load_nm =
      (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad) * turned_link_rad +
      u.hardstop_damping_nm_s_rad2 * penetration_rad * w_free / n;
  const double load_nm =
      link_load_nm / (n * p.gearbox.forward_efficiency) + p.motor.damping_nm_s_rad * w_free;
  EXPECT_LT(w, w_free);
  EXPECT_GT(w, w_free * (1.0 - load_nm / drive_nm));
  const long peak_ticks = std::lround(p.amplifier.peak_duration_s / p.integration.control_period_s);
  while (sim.tick_count() < peak_ticks + 5) ASSERT_TRUE(sim.Tick(set).ok());
  EXPECT_EQ(std::abs(sim.input().commanded_current_a[kRightThigh]),
            p.amplifier.continuous_current_a);
}

/// Right thigh motor with its link locked, lossless gearbox, in the USEA spring region: a linear
/// system x = [theta_m, w], J w' = k i - B w - (K_s / n)(theta_m / n - theta_t). Returns the
/// exact state after dt with the current held.
Eigen::Vector2d ExactZohStep(const PlantParameters& p, double link, const Eigen::Vector2d& x,
                             double current, double dt) {
  const double n = p.gearbox.ratio, J = p.motor.inertia_kg_m2, B = p.motor.damping_nm_s_rad;
  const double Ks = p.usea.spring_stiffness_nm_rad, k = p.motor.torque_constant_nm_a;
  Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();  // [A b; 0 0] for x' = A x + b
  aug(0, 1) = 1.0;
  aug(1, 0) = -Ks / (n * n * J);
  aug(1, 1) = -B / J;
  aug(1, 2) = (k * current + Ks * link / n) / J;
  const Eigen::Matrix3d E = (aug * dt).exp();
  return E.topLeftCorner<2, 2>() * x + E.topRightCorner<2, 1>();
}

void CheckZohExactness(const std::string& integrator, double rel_tol) {
  const auto model = LoadModel({"gearbox.forward_efficiency=1", "gearbox.backward_efficiency=1"});
  const auto& p = model->parameters;
  const double n = p.gearbox.ratio;
  const double theta_p = p.usea.pretension_torque_nm / p.usea.spring_stiffness_nm_rad;
  StateVector y = RestState(*model, 0.0, 0.2);
  const double link = 0.0;
  const double ext0 = theta_p + 0.5;  // 0.5 rad into the spring region: 17 N m of preload
  MotorAngle(y, kRightThigh) = n * (link + ext0);
  PlantSimulator sim(model, NamedIntegrator(integrator), y, AllLockedBut(*model, {}));
  // Currents around the 4.9 A that holds the preload, held for one tick each.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> current(4.4, 5.4);
  Eigen::Vector2d x(MotorAngle(y, kRightThigh), 0.0);
  const double dt = p.integration.control_period_s;
  double max_rate = 0;
  for (int k = 0; k < 300; ++k) {
    const double i = current(rng);
    ASSERT_TRUE(sim.TickWithCurrents({i, 0, 0, 0}).ok());
    x = ExactZohStep(p, link, x, i, dt);
    const double angle = sim.state()[state_index::kMotorAngle + kRightThigh];
    const double rate = sim.state()[state_index::kMotorRate + kRightThigh];
    max_rate = std::max(max_rate, std::abs(rate));
    ASSERT_NEAR(angle, x[0], rel_tol * std::abs(x[0])) << "tick " << k;
    ASSERT_NEAR(rate, x[1], rel_tol * (std::abs(x[1]) + 100.0)) << "tick " << k;
    // Still in the spring region (the linear model's premise).
    ASSERT_GT(angle / n - link, theta_p);
  }
  EXPECT_GT(max_rate, 10.0) << "set-up: the motor should move";
}

TEST(ActuatorDynamics, SampledDataMotorIsExactZeroOrderHoldReference) {
  CheckZohExactness("reference", kZohRelTol);
}

TEST(ActuatorDynamics, SampledDataMotorIsExactZeroOrderHoldDefault) {
  CheckZohExactness("default", kZohDefaultRelTol);
}

}  // namespace
}  // namespace kurmet::plant
