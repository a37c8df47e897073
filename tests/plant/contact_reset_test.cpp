// The reset map of one contact point (NextContactPointState): the same transitions whether
// they come from the state at a servo sample or from the guard crossings of a located root.
#include <gtest/gtest.h>

#include "plant/ground_contact.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

/// The state after the reset map (the same state when it makes no change).
ContactPointState Next(const ContactPointState& s, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& v, const ContactForce& f, bool frictionless,
                       GuardCrossings crossings = {}) {
  return NextContactPointState(s, p, v, f, frictionless, crossings).value_or(s);
}

class ContactResetTest : public ::testing::Test {
 protected:
  GroundParameters g = LoadPlantParameters(DefaultPlantConfigPath()).ground;
  const Eigen::Vector3d below{0.3, -0.2, -1e-4};  // 0.1 mm into the ground
  const Eigen::Vector3d above{0.3, -0.2, 1e-4};
  const Eigen::Vector3d on_ground{0.3, -0.2, 0.0};
  const Eigen::Vector3d v{0.05, 0.02, -0.3};
};

TEST_F(ContactResetTest, AirPointTouchesDownBelowTheGroundOrWhenItsHeightFell) {
  const ContactPointState air;
  const ContactForce none;
  EXPECT_EQ(Next(air, above, v, none, false).mode, ContactMode::kAir);
  const ContactPointState down = Next(air, below, v, none, false);
  EXPECT_EQ(down.mode, ContactMode::kStick);
  EXPECT_EQ(down.anchor_m, below.head<2>());
  // At a located root the state is just past the crossing: the height may be exactly zero.
  EXPECT_EQ(Next(air, on_ground, v, none, false).mode, ContactMode::kAir);
  const ContactPointState at_root = Next(air, on_ground, v, none, false, {.height = -1});
  EXPECT_EQ(at_root.mode, ContactMode::kStick);
  EXPECT_EQ(at_root.anchor_m, on_ground.head<2>());
}

TEST_F(ContactResetTest, GroundedPointLiftsOffAboveTheGroundOrWhenItsHeightRose) {
  for (const ContactPointState& s : {Touchdown(below), BreakAway(ContactForce{}, v)}) {
    const ContactForce f = CalcContactForce(g, s, below, v);
    EXPECT_EQ(Next(s, above, v, f, false).mode, ContactMode::kAir);
    EXPECT_EQ(Next(s, on_ground, v, f, false, {.height = +1}).mode, ContactMode::kAir);
    // Lift-off comes first, whatever the stick/slip guard did.
    EXPECT_EQ(Next(s, on_ground, v, f, false, {.height = +1, .stick_slip = -1}).mode,
              ContactMode::kAir);
  }
}

TEST_F(ContactResetTest, StickingPointBreaksAwayOutsideTheConeOrWhenItsGuardFell) {
  const ContactPointState stick = Touchdown({0.3, -0.2, 0});
  // 0.1 mm deep and pressing down at 0.3 m/s, stretched 1 mm along x: F_n = 1.75 + 75 N,
  // |F_t| = 17.5 N, inside the cone (mu_s F_n = 30.7 N). At rest and stretched 5 mm:
  // F_n = 1.75 N, |F_t| = 87.5 N, outside.
  ContactForce inside = CalcContactForce(g, stick, {0.301, -0.2, -1e-4}, {0, 0, -0.3});
  ASSERT_GT(inside.stick_margin_n, 0.0);
  EXPECT_EQ(Next(stick, below, v, inside, false).mode, ContactMode::kStick);
  const ContactPointState crossed = Next(stick, below, v, inside, false, {.stick_slip = -1});
  EXPECT_EQ(crossed.mode, ContactMode::kSlip);
  // It slides against the force it held.
  EXPECT_TRUE(crossed.slip_direction.isApprox(-inside.force_W_n.head<2>().normalized()));

  ContactForce outside = CalcContactForce(g, stick, {0.305, -0.2, -1e-4}, {0, 0, 0});
  ASSERT_LT(outside.stick_margin_n, 0.0);
  EXPECT_EQ(Next(stick, below, v, outside, false).mode, ContactMode::kSlip);
  // A guard that rose (the margin came back inside) changes nothing.
  EXPECT_EQ(Next(stick, below, v, inside, false, {.stick_slip = +1}).mode, ContactMode::kStick);
}

TEST_F(ContactResetTest, SlidingPointSticksWhereItStandsWhenItsSlipVelocityReverses) {
  const ContactPointState slip = BreakAway(ContactForce{}, {1, 0, 0});  // slides along +x
  const Eigen::Vector3d forward(0.1, 0, 0), backward(-0.1, 0, 0);
  const ContactForce moving = CalcContactForce(g, slip, below, forward);
  const ContactForce reversed = CalcContactForce(g, slip, below, backward);
  ASSERT_GT(moving.slip_speed_m_s, 0.0);
  ASSERT_LT(reversed.slip_speed_m_s, 0.0);
  EXPECT_EQ(Next(slip, below, forward, moving, false).mode, ContactMode::kSlip);
  for (const ContactPointState& next :
       {Next(slip, below, backward, reversed, false),
        Next(slip, below, forward, moving, false, {.stick_slip = -1})}) {
    EXPECT_EQ(next.mode, ContactMode::kStick);
    EXPECT_EQ(next.anchor_m, below.head<2>());
  }
}

TEST_F(ContactResetTest, OnFrictionlessGroundNothingSticks) {
  const ContactPointState stick = Touchdown(below);
  const ContactForce f = CalcContactForce(g, stick, below, {0, 0, 0});
  ASSERT_GT(f.stick_margin_n, 0.0);  // inside the cone of the nominal ground
  EXPECT_EQ(Next(stick, below, v, f, true).mode, ContactMode::kSlip);
  const ContactPointState slip = BreakAway(ContactForce{}, {1, 0, 0});
  const ContactForce reversed = CalcContactForce(g, slip, below, {-0.1, 0, 0});
  EXPECT_EQ(Next(slip, below, v, reversed, true).mode, ContactMode::kSlip);
  EXPECT_EQ(Next(slip, below, v, reversed, true, {.stick_slip = -1}).mode, ContactMode::kSlip);
  GroundParameters frictionless = g;
  frictionless.static_friction = 0.0;
  frictionless.kinetic_friction = 0.0;
  EXPECT_TRUE(IsFrictionless(frictionless));
  EXPECT_FALSE(IsFrictionless(g));
}

TEST_F(ContactResetTest, NoStateWhenThePointKeepsItsOwn) {
  EXPECT_FALSE(NextContactPointState(ContactPointState{}, above, v, ContactForce{}, false));
  const ContactPointState stick = Touchdown(below);
  EXPECT_FALSE(
      NextContactPointState(stick, below, v, CalcContactForce(g, stick, below, {0, 0, 0}), false));
}

TEST_F(ContactResetTest, OneChangePerCall) {
  // An air point that arrives below the ground outside any cone touches down first; the
  // break-away needs the force of its new mode, hence the next call.
  const ContactPointState air;
  const ContactPointState down = Next(air, below, v, ContactForce{}, false);
  ASSERT_EQ(down.mode, ContactMode::kStick);
  const ContactForce f = CalcContactForce(g, down, below, {2.0, 0, -0.3});  // fast sideways
  ASSERT_LT(f.stick_margin_n, 0.0);
  EXPECT_EQ(Next(down, below, {2.0, 0, -0.3}, f, false).mode, ContactMode::kSlip);
}

}  // namespace
}  // namespace kurmet::plant
