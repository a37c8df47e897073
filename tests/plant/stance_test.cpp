// T3, T4 and T9 (physics.md §5): the locked-leg robot standing on the ground springs. Expected
// values come from the hand bookkeeping of plant_test_support.hpp: the pitch balance of
// gravity against vertical spring forces at the foot points, solved independently.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::HandFootPointsB;
using test::HandLockedRobot;
using test::HandPitchTorque;
using test::HandStaticElevation;
using test::HandWorld;
using test::LoadModel;
using test::RestState;

// Static settling: after 1.5 s the residual oscillation (damping ratio ~0.5 with three points
// per foot) is far below this; penetrations are known to the bisection's 1e-15 rad.
constexpr double kPenetrationTol_m = 1e-6;  // physics.md T3: 1 um
// The same at the boom: 1 um at the farther foot, 2.26 m from the pivot.
constexpr double kElevationTol_rad = kPenetrationTol_m / 2.26;
// Natural frequency: a 0.2 mrad perturbation of a ~2 mrad deflection keeps the ground
// springs' lever-arm nonlinearity below 1e-5, and the zero crossings are interpolated with
// cubic Hermite polynomials (error ~ (w dt)^4 / 384 ~ 1e-8 of the period).
constexpr double kPeriodRelTol = 1e-4;
// Damping ratio from two successive peaks: linear theory, peaks interpolated by a parabola
// through three ticks (error ~ (w dt)^2 / 12 ~ 2e-4 of the amplitude on each peak).
constexpr double kDampingRatioRelTol = 2e-3;
// Undamped: successive peaks equal up to the parabolic interpolation of each (2e-4, above).
constexpr double kPeakRelTol = 1e-3;
// Coulomb deceleration of the yaw: the pitch balance sum N_i x_i = M g x_c holds up to the
// centripetal moment psi'^2 I_xz ~ 0.1 N m of 340 N m, and the slip directions are updated at
// ticks (cos error ~ (psi' dt)^2); physics.md T9 allows 1%, this is that bound x 5.
constexpr double kYawDecelRelTol = 2e-3;

HybridState LegsAndYawLocked(const PlantModel& model, bool lock_yaw) {
  HybridState h = InitialHybridState(model);
  for (int j = kRightHip; j <= kLeftKnee; ++j) h.joint_locked[j] = true;
  h.joint_locked[kBoomYaw] = lock_yaw;
  return h;
}

double Elevation(const PlantSimulator& s) {
  return s.state()[kBoomElevation];
}
double ElevationRate(const PlantSimulator& s) {
  return s.state()[state_index::kJointRate + kBoomElevation];
}

TEST(Stance, StaticSettlingOnTheElevenPointFeet) {
  const auto model = LoadModel({"ground.static_friction=0", "ground.kinetic_friction=0"});
  const auto& p = model->parameters;
  const double e_star = HandStaticElevation(p);
  // Start with the feet 1 mm above the ground and let the ground dampers settle it.
  PlantSimulator sim(model, NamedIntegrator("reference"), RestState(*model, 0.0, 0.5e-3),
                     LegsAndYawLocked(*model, true));
  for (int k = 0; k < 1500; ++k) ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());

  // Boom pitch: the ground carries the robot's weight moment.
  EXPECT_NEAR(Elevation(sim), e_star, kElevationTol_rad);
  // Penetration of every foot point, against the hand geometry at the hand equilibrium.
  const auto hand_points = HandFootPointsB(p);
  const PlantEvaluation& eval = sim.EvalAccelerations();
  // With a 28 mm foot and 18 deg between points the neighbours sit r(1 - cos 18 deg) = 1.4 mm
  // above the tip: about 2 mm of penetration puts three points of each foot on the ground, and
  // the simulator must have exactly the hand's points in contact.
  for (std::size_t c = 0; c < hand_points.size(); ++c) {
    const double hand_z = HandWorld(p, e_star, hand_points[c]).z();
    EXPECT_NEAR(eval.kinematics.p_W_point[c].z(), hand_z, kPenetrationTol_m) << "point " << c;
    EXPECT_EQ(sim.hybrid().contact[c].mode != ContactMode::kAir, hand_z < 0.0) << "point " << c;
    if (hand_z < 0.0) {
      EXPECT_NEAR(eval.contact[c].normal_n, p.ground.normal_stiffness_n_m * -hand_z,
                  p.ground.normal_stiffness_n_m * kPenetrationTol_m)
          << "point " << c;
    } else {
      EXPECT_EQ(eval.contact[c].normal_n, 0.0) << "point " << c;
    }
  }
  // Total vertical force = weight moment / lever arm, i.e. the pitch balance.
  const test::HandRigid r = HandLockedRobot(p);
  double moment = 0;
  for (std::size_t c = 0; c < hand_points.size(); ++c) {
    moment += eval.contact[c].force_W_n.z() * eval.kinematics.p_W_point[c].x();
  }
  const double weight_moment = r.mass_kg * p.gravity_m_s2 * HandWorld(p, e_star, r.com_B).x();
  EXPECT_NEAR(moment, weight_moment, 1e-4 * weight_moment);
}

/// The period of e(t) - e_star from upward zero crossings, interpolated with cubic Hermite
/// polynomials on each tick; and the successive maxima of e - e_star.
struct Oscillation {
  std::vector<double> crossings_s;
  std::vector<double> peaks_rad;
};

Oscillation Record(PlantSimulator& sim, double e_star, int ticks) {
  Oscillation o;
  const double dt = sim.model().parameters.integration.control_period_s;
  double t0 = sim.time_s(), x0 = Elevation(sim) - e_star, v0 = ElevationRate(sim);
  double xm1 = NAN;  // the sample before (t0, x0), for peak interpolation
  for (int k = 0; k < ticks; ++k) {
    if (!sim.TickWithCurrents({0, 0, 0, 0}).ok()) return o;
    const double t1 = sim.time_s(), x1 = Elevation(sim) - e_star, v1 = ElevationRate(sim);
    if (x0 < 0.0 && x1 >= 0.0) {
      o.crossings_s.push_back(test::HermiteZeroCrossing(t0, dt, x0, v0, x1, v1));
    }
    if (!std::isnan(xm1) && x0 > xm1 && x0 >= x1 && x0 > 0.0) {
      // Parabola through the three samples around the maximum.
      const double a = 0.5 * (xm1 + x1) - x0, b = 0.5 * (x1 - xm1);
      o.peaks_rad.push_back(x0 - b * b / (4 * a));
    }
    xm1 = x0;
    t0 = t1;
    x0 = x1;
    v0 = v1;
  }
  return o;
}

/// Linearised stance: pitch stiffness k = -d(torque)/de at e_star and the pitch inertia.
struct StanceLinearisation {
  double e_star, stiffness, inertia, damping;
};

StanceLinearisation Linearise(const PlantParameters& p) {
  StanceLinearisation l;
  l.e_star = HandStaticElevation(p);
  const double h = 1e-7;
  l.stiffness = -(HandPitchTorque(p, l.e_star + h) - HandPitchTorque(p, l.e_star - h)) / (2 * h);
  l.inertia = HandLockedRobot(p).inertia_about_pivot_B(1, 1);
  // A vertical damper c at each point in contact gives a pitch damping c x_i dz_i/de = c x_i^2.
  l.damping = 0;
  for (const auto& b : HandFootPointsB(p)) {
    const Eigen::Vector3d w = HandWorld(p, l.e_star, b);
    if (w.z() < 0.0) l.damping += p.ground.normal_damping_n_s_m * w.x() * w.x();
  }
  return l;
}

TEST(Stance, NaturalFrequencyOnSinglePointFeet) {
  const auto model = LoadModel({"foot.contact_points=1", "ground.normal_damping_n_s_m=0",
                                "ground.static_friction=0", "ground.kinetic_friction=0"});
  // The pitch stiffness is that of the hand's pitch balance (physics.md T4: about
  // K_g,n (r1^2 + r2^2) with r = 2.08, 2.26 m, plus a small gravity term).
  const StanceLinearisation l = Linearise(model->parameters);
  const double expected_period = 2.0 * std::numbers::pi * std::sqrt(l.inertia / l.stiffness);

  PlantSimulator sim(model, NamedIntegrator("reference"), RestState(*model, 0.0, l.e_star + 2e-4),
                     LegsAndYawLocked(*model, true));
  const Oscillation o = Record(sim, l.e_star, 800);
  ASSERT_GE(o.crossings_s.size(), 5u);
  const double period = (o.crossings_s.back() - o.crossings_s.front()) /
                        static_cast<double>(o.crossings_s.size() - 1);
  EXPECT_NEAR(period, expected_period, kPeriodRelTol * expected_period);
  // Undamped: the peaks do not decay.
  ASSERT_GE(o.peaks_rad.size(), 3u);
  EXPECT_NEAR(o.peaks_rad.back(), o.peaks_rad.front(), kPeakRelTol * o.peaks_rad.front());
}

TEST(Stance, DampingRatioOnSinglePointFeet) {
  const auto model =
      LoadModel({"foot.contact_points=1", "ground.static_friction=0", "ground.kinetic_friction=0"});
  const StanceLinearisation l = Linearise(model->parameters);
  const double zeta = l.damping / (2.0 * std::sqrt(l.stiffness * l.inertia));
  // Table A.10's 250 N s/m gives ~0.33 (physics.md T4: 0.134 with 100 N s/m). The logarithmic
  // decrement below needs an underdamped mode whose decay one period shows clearly.
  ASSERT_TRUE(zeta > 0.05 && zeta < 0.7) << "set-up: damping ratio " << zeta;
  const double wn = std::sqrt(l.stiffness / l.inertia);
  const double expected_period = 2.0 * std::numbers::pi / (wn * std::sqrt(1.0 - zeta * zeta));
  // Small amplitude: the dampers never try to pull (K pen >> c v).
  PlantSimulator sim(model, NamedIntegrator("reference"), RestState(*model, 0.0, l.e_star + 2e-4),
                     LegsAndYawLocked(*model, true));
  const Oscillation o = Record(sim, l.e_star, 300);
  ASSERT_GE(o.crossings_s.size(), 2u);
  ASSERT_GE(o.peaks_rad.size(), 2u);
  const double period = o.crossings_s[1] - o.crossings_s[0];
  EXPECT_NEAR(period, expected_period, kPeriodRelTol * expected_period);
  // Logarithmic decrement between successive peaks: 2 pi zeta / sqrt(1 - zeta^2).
  const double delta = std::log(o.peaks_rad[0] / o.peaks_rad[1]);
  const double measured_zeta =
      delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta);
  EXPECT_NEAR(measured_zeta, zeta, kDampingRatioRelTol * zeta);
}

TEST(Stance, CoulombSlidingDeceleratesTheYaw) {
  // physics.md T9: sliding feet, yaw rate given. Sum N_i r_i = M g x_c (pitch balance), so
  // psi'' = -mu_k M g x_c / I_yaw whatever the split between the feet.
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const double e_star = [&] {
    // Friction is horizontal, so it does not change the vertical balance.
    PlantParameters frictionless = p;
    frictionless.ground.static_friction = frictionless.ground.kinetic_friction = 0;
    return HandStaticElevation(frictionless);
  }();
  const test::HandRigid r = HandLockedRobot(p);
  const double c = std::cos(e_star), s = std::sin(e_star);
  Eigen::Matrix3d R;  // R_WB = Ry(-e)
  R << c, 0, -s, 0, 1, 0, s, 0, c;
  const double I_yaw = (R * r.inertia_about_pivot_B * R.transpose())(2, 2);
  const double weight_moment = r.mass_kg * p.gravity_m_s2 * HandWorld(p, e_star, r.com_B).x();
  const double expected = -p.ground.kinetic_friction * weight_moment / I_yaw;

  const double rate0 = 0.5;
  StateVector y = RestState(*model, 0.0, e_star);
  JointRate(y, kBoomYaw) = rate0;
  PlantSimulator sim(model, NamedIntegrator("reference"), y, LegsAndYawLocked(*model, false));
  const auto yaw_rate = [&] { return sim.state()[state_index::kJointRate + kBoomYaw]; };
  double rate_a = NAN, rate_b = NAN;
  const double t_a = 0.05, t_b = 0.25;
  bool all_sliding = true;
  for (int k = 0; k < 250; ++k) {
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
    if (sim.tick_count() == std::lround(t_a / 1e-3)) rate_a = yaw_rate();
    if (sim.tick_count() >= std::lround(t_a / 1e-3)) {
      for (const auto& pt : sim.hybrid().contact) all_sliding &= pt.mode != ContactMode::kStick;
    }
  }
  rate_b = yaw_rate();
  EXPECT_TRUE(all_sliding) << "set-up: the feet should slide the whole time";
  const double measured = (rate_b - rate_a) / (t_b - t_a);
  EXPECT_NEAR(measured, expected, kYawDecelRelTol * std::abs(expected));
  // Once stopped the feet stick: at the expected stopping time + 0.3 s the yaw is still.
  const double t_stop = rate0 / -expected;
  while (sim.time_s() < t_stop + 0.3) ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
  EXPECT_LT(std::abs(yaw_rate()), 1e-3 * rate0);
}

}  // namespace
}  // namespace kurmet::plant
