// Penalty ground contact with stick and slip at one point (Sec. 2.3.4, Table A.10).
#include "plant/ground_contact.hpp"

#include <gtest/gtest.h>

#include <random>

#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

// Forces are O(100 N) from a few products: a few ulps.
constexpr double kForceTol_n = 1e-10;

class GroundContactTest : public ::testing::Test {
 protected:
  GroundParameters g = LoadPlantParameters(DefaultPlantConfigPath()).ground;
};

TEST_F(GroundContactTest, NoForceInTheAir) {
  const ContactForce f = CalcContactForce(g, ContactPointState{}, {0.1, 0.2, -0.01}, {1, 0, -1});
  EXPECT_TRUE(f.force_W_n.isZero(0.0));
  EXPECT_EQ(f.potential_energy_j, 0.0);
}

TEST_F(GroundContactTest, NormalForceIsSpringDamperAndNeverPulls) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(-1e-3, 5e-3), vz(-2.0, 2.0);
  ContactPointState s = Touchdown({0, 0, 0});
  int pulled_clamped = 0;
  for (int i = 0; i < 5000; ++i) {
    const double pen = depth(rng), v = vz(rng);
    const ContactForce f = CalcContactForce(g, s, {0, 0, -pen}, {0, 0, v});
    const double unclamped = g.normal_stiffness_n_m * pen - g.normal_damping_n_s_m * v;
    EXPECT_GE(f.normal_n, 0.0);
    EXPECT_EQ(f.force_W_n.z(), f.normal_n);
    if (unclamped > 0) {
      EXPECT_NEAR(f.normal_n, unclamped, kForceTol_n);
    } else {
      EXPECT_EQ(f.normal_n, 0.0);
      ++pulled_clamped;
    }
  }
  EXPECT_GT(pulled_clamped, 100);  // the clamp was exercised
}

TEST_F(GroundContactTest, StickingPointFeelsTheAnchorSpringDamper) {
  ContactPointState s = Touchdown({1.0, 2.0, 0.0});
  EXPECT_EQ(s.mode, ContactMode::kStick);
  EXPECT_EQ(s.anchor_m, Eigen::Vector2d(1.0, 2.0));
  const Eigen::Vector3d p(1.001, 1.9995, -0.002), v(0.01, -0.02, -0.1);
  const ContactForce f = CalcContactForce(g, s, p, v);
  const Eigen::Vector2d stretch(0.001, -0.0005);
  const Eigen::Vector2d ft =
      -g.tangential_stiffness_n_m * stretch - g.tangential_damping_n_s_m * v.head<2>();
  const double fn = g.normal_stiffness_n_m * 0.002 + g.normal_damping_n_s_m * 0.1;
  EXPECT_NEAR(f.normal_n, fn, kForceTol_n);
  EXPECT_NEAR((f.force_W_n.head<2>() - ft).norm(), 0.0, kForceTol_n);
  EXPECT_NEAR(f.stick_margin_n, g.static_friction * fn - ft.norm(), kForceTol_n);
  EXPECT_NEAR(f.potential_energy_j,
              0.5 * g.normal_stiffness_n_m * 0.002 * 0.002 +
                  0.5 * g.tangential_stiffness_n_m * stretch.squaredNorm(),
              1e-13);  // 0.05 J from sums of O(1e4 * 1e-6) terms: round-off
}

TEST_F(GroundContactTest, SlidingForceIsKineticFrictionTimesNormal) {
  ContactPointState s;
  s.mode = ContactMode::kSlip;
  s.slip_direction = Eigen::Vector2d(0.6, 0.8);
  const Eigen::Vector3d p(0.3, 0.4, -0.003), v(0.5, 0.2, 0.05);
  const ContactForce f = CalcContactForce(g, s, p, v);
  const double fn = g.normal_stiffness_n_m * 0.003 - g.normal_damping_n_s_m * 0.05;
  EXPECT_NEAR(f.normal_n, fn, kForceTol_n);
  EXPECT_NEAR(f.force_W_n.x(), -g.kinetic_friction * fn * 0.6, kForceTol_n);
  EXPECT_NEAR(f.force_W_n.y(), -g.kinetic_friction * fn * 0.8, kForceTol_n);
  EXPECT_NEAR(f.slip_speed_m_s, 0.5 * 0.6 + 0.2 * 0.8, 1e-15);
}

TEST_F(GroundContactTest, BreakAwaySlidesAgainstTheHeldFriction) {
  ContactPointState stick = Touchdown({0, 0, 0});
  const Eigen::Vector3d p(0.01, 0.0, -0.002), v(0.3, 0.0, 0.0);  // spring pulls -x
  const ContactForce f = CalcContactForce(g, stick, p, v);
  ASSERT_LT(f.stick_margin_n, 0.0);  // set-up: outside the static cone
  const ContactPointState slip = BreakAway(f, v);
  EXPECT_EQ(slip.mode, ContactMode::kSlip);
  EXPECT_NEAR((slip.slip_direction - Eigen::Vector2d(1, 0)).norm(), 0.0, 1e-15);
  // Friction jumps from the static limit to mu_k F_n at break-away (Coulomb).
  const ContactForce after = CalcContactForce(g, slip, p, v);
  EXPECT_NEAR(after.force_W_n.head<2>().norm(), g.kinetic_friction * after.normal_n, kForceTol_n);
}

TEST_F(GroundContactTest, StickAnchorsWhereThePointStandsAndStoresNoEnergy) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(1e-4, 4e-3);
  for (int i = 0; i < 200; ++i) {
    ContactPointState slip;
    slip.mode = ContactMode::kSlip;
    slip.slip_direction = Eigen::Vector2d(u(rng), u(rng)).normalized();
    const Eigen::Vector3d p(u(rng), u(rng), -depth(rng));
    // At the stick root the slip velocity is zero; the normal velocity is whatever it is.
    const Eigen::Vector3d v(0, 0, 0.05 * u(rng));
    const ContactForce before = CalcContactForce(g, slip, p, v);
    const ContactPointState stick = Stick(p);
    EXPECT_EQ(stick.mode, ContactMode::kStick);
    EXPECT_NEAR((stick.anchor_m - p.head<2>()).norm(), 0.0, 1e-15);
    const ContactForce after = CalcContactForce(g, stick, p, v);
    // The normal force is unchanged; the tangential spring starts relaxed, so its elastic
    // energy is only the normal spring's: sticking creates no energy.
    EXPECT_NEAR(after.normal_n, before.normal_n, kForceTol_n);
    EXPECT_NEAR(after.force_W_n.head<2>().norm(), 0.0, kForceTol_n);
    EXPECT_NEAR(after.potential_energy_j, before.potential_energy_j, 1e-12);
    EXPECT_GE(after.stick_margin_n, -kForceTol_n);
  }
}

TEST_F(GroundContactTest, ZeroNormalForceBreakAwayFollowsTheVelocity) {
  ContactForce f;  // no force at all
  const ContactPointState s = BreakAway(f, {0.0, -2.0, 0.0});
  EXPECT_NEAR((s.slip_direction - Eigen::Vector2d(0, -1)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace kurmet::plant
