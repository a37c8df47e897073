// T1 (physics.md §5): with the legs locked and the feet clear of the ground, "free flight" is
// a pendulum on the boom. Expected values come from the hand bookkeeping of the locked robot
// (plant_test_support.hpp), not from the model's mass matrix or energy code.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::HandLockedRobot;
using test::HandWorld;
using test::LoadModel;
using test::RestState;

// Accelerations are a 6x6 solve of O(100) numbers: relative round-off.
constexpr double kAccelRelTol = 1e-10;
// Apex elevation: the reference integrator (DP5, rtol 1e-10) over ~150 ms plus the parabolic
// interpolation between the two ticks around the apex (jerk * dt^3 ~ 1e-11 rad).
constexpr double kApexTol_rad = 1e-8;

PlantSimulator MakeLockedLegSimulator(std::shared_ptr<const PlantModel> model, const StateVector& y,
                                      const std::string& integrator, bool lock_yaw) {
  HybridState h = InitialHybridState(*model);
  for (int j = kRightHip; j <= kLeftKnee; ++j) h.joint_locked[j] = true;
  h.joint_locked[kBoomYaw] = lock_yaw;
  return PlantSimulator(model, NamedIntegrator(integrator), y, h);
}

TEST(BoomPendulum, AngularAccelerationIsGravityMomentOverPitchInertia) {
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const test::HandRigid robot = HandLockedRobot(p);
  for (double e : {0.1, 0.2, 0.3}) {  // feet clear of the ground
    PlantSimulator sim =
        MakeLockedLegSimulator(model, RestState(*model, 0.0, e), "reference", true);
    const double x_com = HandWorld(p, e, robot.com_B).x();
    const double expected =
        -robot.mass_kg * p.gravity_m_s2 * x_com / robot.inertia_about_pivot_B(1, 1);
    EXPECT_NEAR(sim.EvalAccelerations().joint_acceleration[kBoomElevation], expected,
                kAccelRelTol * std::abs(expected))
        << "elevation " << e;
  }
}

TEST(BoomPendulum, EffectiveGravityAtTheTorsoIsAboveG) {
  // Released with the boom level, the torso centre falls at g_eff = R M g x_c / I (R its radius,
  // M g x_c the weight moment about the pivot, I the pitch inertia). A point mass at R would
  // fall at exactly g; the boom's own 2.7 kg, with its centre of mass at 1 m but its inertia
  // (3.6 kg m^2) less than m R x_c = 5.9 kg m^2, adds more weight moment than inertia, and
  // lifts g_eff above g (physics.md: 10.03 m/s^2 with rounded tables; 10.05 with these).
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const test::HandRigid robot = HandLockedRobot(p);
  const double R = model->torso_centre_radius_m;
  const double hand_g_eff =
      R * robot.mass_kg * p.gravity_m_s2 * robot.com_B.x() / robot.inertia_about_pivot_B(1, 1);
  PlantSimulator sim =
      MakeLockedLegSimulator(model, RestState(*model, 0.0, 0.0), "reference", true);
  const double g_eff = -sim.EvalAccelerations().joint_acceleration[kBoomElevation] * R;
  EXPECT_NEAR(g_eff, hand_g_eff, kAccelRelTol * hand_g_eff);
  // The boom's excess over g is 0.24 m/s^2, far beyond any round-off.
  EXPECT_GT(g_eff, p.gravity_m_s2 + 0.1);
}

TEST(BoomPendulum, ApexMatchesTheExactEnergyIntegral) {
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const test::HandRigid robot = HandLockedRobot(p);
  const double I = robot.inertia_about_pivot_B(1, 1);
  const double X = robot.com_B.x(), Z = robot.com_B.z();
  const double gM = p.gravity_m_s2 * robot.mass_kg;

  const double e0 = 0.1;                                    // feet 0.21 m up
  const double rate0 = 1.5 / model->torso_centre_radius_m;  // torso rising at 1.5 m/s
  // 1/2 I rate^2 + g M (X sin e + Z cos e) = const  =>  X sin e_a + Z cos e_a = K.
  const double K = X * std::sin(e0) + Z * std::cos(e0) + 0.5 * I * rate0 * rate0 / gM;
  const double expected_apex = std::asin(K / std::hypot(X, Z)) - std::atan2(Z, X);

  StateVector y = RestState(*model, 0.0, e0);
  JointRate(y, kBoomElevation) = rate0;
  PlantSimulator sim = MakeLockedLegSimulator(model, y, "reference", true);
  const double dt = p.integration.control_period_s;
  double e_prev = e0, rate_prev = rate0, apex = NAN;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
    const double e = sim.state()[kBoomElevation];
    const double rate = sim.state()[state_index::kJointRate + kBoomElevation];
    if (rate_prev > 0.0 && rate <= 0.0) {
      const double a = (rate - rate_prev) / dt;
      apex = e_prev + 0.5 * rate_prev * (-rate_prev / a);
      break;
    }
    e_prev = e;
    rate_prev = rate;
  }
  ASSERT_FALSE(std::isnan(apex)) << "no apex";
  EXPECT_NEAR(apex, expected_apex, kApexTol_rad);
  // The feet never touched: a pendulum, not a hop.
  for (const auto& c : sim.hybrid().contact) EXPECT_EQ(c.mode, ContactMode::kAir);
  // Torso rise from Eq. C.1, for the record: about 0.11 m for 1.5 m/s (physics.md T1).
  const double rise = TorsoHeight(*model, apex) - TorsoHeight(*model, e0);
  EXPECT_GT(rise, 0.09);
  EXPECT_LT(rise, 0.13);
}

TEST(BoomPendulum, MotorsAtRestStayAtRest) {
  // The USEAs rest unloaded (spring against pretensioned hardstop) and the links are locked:
  // with zero current nothing moves the motors.
  const auto model = LoadModel();
  StateVector y = RestState(*model, 0.0, 0.2);
  JointRate(y, kBoomElevation) = 0.5;
  PlantSimulator sim = MakeLockedLegSimulator(model, y, "reference", true);
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
  for (int a = 0; a < kNumActuators; ++a) {
    EXPECT_NEAR(sim.state()[state_index::kMotorAngle + a], y[state_index::kMotorAngle + a], 1e-9);
  }
}

}  // namespace
}  // namespace kurmet::plant
