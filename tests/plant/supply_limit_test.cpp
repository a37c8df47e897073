// The supply's current and power limit per leg (Table A.9, plant/dc_motor.hpp): when the two
// motors of a leg would together draw more than the leg's three SWS600L-48 units can give,
// both armature currents are scaled by one factor so that the draw meets the limit.
//
// The expected values are computed here by hand from the thesis' numbers: a motor's
// electrical power is i (i R + k_b w) (Eq. 2.11; a regenerating motor draws nothing) and the
// factor is found by bisection on the leg's draw, not by the quadratic the code solves.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "plant/dc_motor.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_dynamics.hpp"
#include "plant/plant_simulator.hpp"
#include "tests/plant/plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::LoadModel;
using test::RestState;

// Table A.4 and A.9.
constexpr double kResistance_ohm = 0.386;
constexpr double kBackEmf_v_s_rad = 0.0276;
constexpr double kVoltage_v = 48.0;
constexpr double kUnitPeakCurrent_a = 13.0;
constexpr double kUnitPeakPower_w = 624.0;
constexpr int kUnitsPerLeg = 3;  // six units in two arrays of three, one array per leg
constexpr double kLegLimit_w = kUnitsPerLeg * kUnitPeakPower_w;  // = 3 x 48 V x 13 A = 1872 W

// The currents are O(10 A) from a square root and a few products: well inside 1e-9 A.
constexpr double kSupplyCurrentTol_a = 1e-9;
constexpr double kPowerTol_w = 1e-6;

double HandMotorPower(double i_a, double w_rad_s) {
  return i_a * (i_a * kResistance_ohm + kBackEmf_v_s_rad * w_rad_s);
}

double HandLegDraw(double s, const std::array<double, 2>& i, const std::array<double, 2>& w) {
  double draw = 0;
  for (int k = 0; k < 2; ++k) draw += std::max(0.0, HandMotorPower(s * i[k], w[k]));
  return draw;
}

/// The factor by bisection: the draw grows with s, the factor is where it meets the limit.
double HandScale(const std::array<double, 2>& i, const std::array<double, 2>& w) {
  if (HandLegDraw(1.0, i, w) <= kLegLimit_w) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int n = 0; n < 200; ++n) {
    const double mid = 0.5 * (lo + hi);
    (HandLegDraw(mid, i, w) > kLegLimit_w ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

class SupplyLimitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto& p = model->parameters;
    ASSERT_EQ(p.motor.winding_resistance_ohm, kResistance_ohm);
    ASSERT_EQ(p.motor.back_emf_constant_v_s_rad, kBackEmf_v_s_rad);
    ASSERT_EQ(p.supply.voltage_v, kVoltage_v);
    ASSERT_EQ(p.supply.unit_peak_current_a, kUnitPeakCurrent_a);
    ASSERT_EQ(p.supply.unit_peak_power_w, kUnitPeakPower_w);
    ASSERT_EQ(p.supply.units_per_leg, kUnitsPerLeg);
  }

  /// The forces with the right leg's motors at these rates and commands, the left leg's
  /// at rest with no current; each leg's supply draw from the evaluation's currents.
  struct Evaluated {
    PlantEvaluation e;
    std::array<double, kNumLegs> leg_supply_power_w;
  };
  Evaluated RightLeg(const PlantModel& m, const std::array<double, 2>& command_a,
                     const std::array<double, 2>& rate_rad_s) const {
    StateVector y = RestState(m, 0.0, 0.2);
    MotorRate(y, kRightThigh) = rate_rad_s[0];
    MotorRate(y, kRightShank) = rate_rad_s[1];
    PlantInput input;
    input.commanded_current_a = {command_a[0], command_a[1], 0.0, 0.0};
    Evaluated r;
    CalcForces(m, InitialHybridState(m), input, y, r.e);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      r.leg_supply_power_w[leg] = LegSupplyPower(m, y, r.e, leg);
    }
    return r;
  }

  std::shared_ptr<const PlantModel> model = LoadModel();
};

TEST_F(SupplyLimitTest, TheLegLimitIsThreeUnitsOfTableA9) {
  EXPECT_EQ(model->motor.leg_supply_power_limit_w, 1872.0);
  // The current limit is a power limit at the supply voltage; the lower of the two binds.
  const auto low_current = LoadModel({"supply.unit_peak_current_a=10"});
  EXPECT_EQ(low_current->motor.leg_supply_power_limit_w, 3 * 48.0 * 10.0);
}

TEST_F(SupplyLimitTest, BothMotorsDrivenHardAtSpeedShareOneFactor) {
  // The high jump's case: both motors of a leg at the amplifier's 20 A peak, thrusting (thigh
  // positive, shank negative, Table 3.1) near the speed where 48 V can still drive 20 A
  // ((48 V - 20 A R) / k_b = 1459 rad/s): 957.6 W each, 1915 W together.
  const std::array<double, 2> i = {20.0, -20.0}, w = {1455.0, -1455.0};
  ASSERT_GT(HandLegDraw(1.0, i, w), kLegLimit_w);
  const double s = HandScale(i, w);
  EXPECT_LT(s, 0.99);
  const auto [e, leg_power_w] = RightLeg(*model, i, w);
  EXPECT_NEAR(e.armature_current_a[kRightThigh], s * i[0], kSupplyCurrentTol_a);
  EXPECT_NEAR(e.armature_current_a[kRightShank], s * i[1], kSupplyCurrentTol_a);
  EXPECT_NEAR(leg_power_w[kRightLeg], kLegLimit_w, kPowerTol_w);
  EXPECT_EQ(e.armature_current_a[kLeftThigh], 0.0);
  EXPECT_EQ(leg_power_w[kLeftLeg], 0.0);
  EXPECT_NEAR(LegSupplyScale(model->motor, i, w), s, 1e-12);

  // The motors feel the limited current: against the same state with the limit lifted, the
  // motor acceleration differs by k_t (i_limited - i) / J_m.
  const auto unlimited =
      LoadModel({"supply.unit_peak_power_w=1e6", "supply.unit_peak_current_a=1e4"});
  const PlantEvaluation free_eval = RightLeg(*unlimited, i, w).e;
  EXPECT_EQ(free_eval.armature_current_a[kRightThigh], i[0]);
  const auto& motor = model->parameters.motor;
  for (int a : {kRightThigh, kRightShank}) {
    const double expected = motor.torque_constant_nm_a *
                            (e.armature_current_a[a] - free_eval.armature_current_a[a]) /
                            motor.inertia_kg_m2;
    EXPECT_NEAR(e.motor_acceleration_rad_s2[a] - free_eval.motor_acceleration_rad_s2[a], expected,
                1e-6 * std::abs(expected))
        << a;
  }
}

TEST_F(SupplyLimitTest, WithinTheLimitTheCurrentsAreUntouched) {
  // 20 A each at 1000 rad/s: 2 x 20 A x (7.72 V + 27.6 V) = 1413 W.
  const std::array<double, 2> i = {20.0, -20.0}, w = {1000.0, -1000.0};
  const auto [e, leg_power_w] = RightLeg(*model, i, w);
  EXPECT_EQ(e.armature_current_a[kRightThigh], i[0]);
  EXPECT_EQ(e.armature_current_a[kRightShank], i[1]);
  EXPECT_NEAR(leg_power_w[kRightLeg], HandLegDraw(1.0, i, w), kPowerTol_w);
  EXPECT_NEAR(leg_power_w[kRightLeg], 1412.8, 1e-9);
}

TEST_F(SupplyLimitTest, ARegeneratingMotorDrawsNothingAndIsNotCredited) {
  // The thigh alone draws 50 A x (19.3 V + 22.08 V) = 2069 W; the shank brakes at +10 A while
  // turning at -800 rad/s and returns 182 W, which the supply cannot take.
  const std::array<double, 2> i = {50.0, 10.0}, w = {800.0, -800.0};
  ASSERT_LT(HandMotorPower(i[1], w[1]), 0.0);
  const double s = HandScale(i, w);
  EXPECT_EQ(s, HandScale({i[0], 0.0}, w));  // as if the shank had no current
  // Credited to the thigh, the 182 W the shank returns would leave a net draw of 1887 W and
  // a factor nearer 1.
  double lo = 0.0, hi = 1.0;
  for (int n = 0; n < 200; ++n) {
    const double mid = 0.5 * (lo + hi);
    const double net = HandMotorPower(mid * i[0], w[0]) + HandMotorPower(mid * i[1], w[1]);
    (net > kLegLimit_w ? hi : lo) = mid;
  }
  ASSERT_GT(lo - s, 1e-3);
  const auto [e, leg_power_w] = RightLeg(*model, i, w);
  EXPECT_NEAR(e.armature_current_a[kRightThigh], s * i[0], kSupplyCurrentTol_a);
  EXPECT_NEAR(e.armature_current_a[kRightShank], s * i[1], kSupplyCurrentTol_a);
  EXPECT_NEAR(HandMotorPower(e.armature_current_a[kRightThigh], w[0]), kLegLimit_w, kPowerTol_w);
  EXPECT_NEAR(leg_power_w[kRightLeg], kLegLimit_w, kPowerTol_w);
}

TEST_F(SupplyLimitTest, ABrakingMotorThatStopsDrawingLeavesTheSum) {
  // The shank brakes against its rotation harder than its back-EMF (30 A at -300 rad/s: the
  // terminal voltage 11.58 - 8.28 V has the current's sign), drawing 99 W; scaled below
  // s = 0.715 it would regenerate instead. The thigh draws 3574 W (80 A at 500 rad/s), so the
  // factor falls below that and the shank then counts as nothing.
  const std::array<double, 2> i = {80.0, 30.0}, w = {500.0, -300.0};
  ASSERT_GT(HandMotorPower(i[1], w[1]), 0.0);
  const double s = HandScale(i, w);
  ASSERT_LT(HandMotorPower(s * i[1], w[1]), 0.0);
  const auto [e, leg_power_w] = RightLeg(*model, i, w);
  EXPECT_NEAR(e.armature_current_a[kRightThigh], s * i[0], kSupplyCurrentTol_a);
  EXPECT_NEAR(e.armature_current_a[kRightShank], s * i[1], kSupplyCurrentTol_a);
  EXPECT_NEAR(leg_power_w[kRightLeg], kLegLimit_w, kPowerTol_w);
}

TEST_F(SupplyLimitTest, TheSimulatorAppliesItToTheMotorsOfTheLegDrivenHard) {
  // Legs locked, the right leg's motors spinning at 1455 rad/s and driven at the amplifiers'
  // 20 A for one tick: at the end of the tick the currents are those of the hand factor at
  // that state. A flywheel on each motor (J_m = 1 kg m^2) keeps the speed in the range where
  // the limit binds over the tick.
  const auto flywheel = LoadModel({"motor.inertia_kg_m2=1"});
  StateVector y = RestState(*flywheel, 0.0, 0.2);
  MotorRate(y, kRightThigh) = 1455.0;
  MotorRate(y, kRightShank) = -1455.0;
  HybridState locked = InitialHybridState(*flywheel);
  for (int j = 0; j < kNumJoints; ++j) locked.joint_locked[j] = true;
  PlantSimulator sim(flywheel, NamedIntegrator("default"), y, locked);
  ASSERT_TRUE(sim.TickWithCurrents({20.0, -20.0, 5.0, -5.0}).ok());
  const std::array<double, 2> w = {sim.state()[state_index::kMotorRate + kRightThigh],
                                   sim.state()[state_index::kMotorRate + kRightShank]};
  const double s = HandScale({20.0, -20.0}, w);
  ASSERT_LT(s, 1.0);
  const PlantEvaluation& e = sim.EvalForces();
  EXPECT_NEAR(e.armature_current_a[kRightThigh], 20.0 * s, kSupplyCurrentTol_a);
  EXPECT_NEAR(e.armature_current_a[kRightShank], -20.0 * s, kSupplyCurrentTol_a);
  EXPECT_EQ(e.armature_current_a[kLeftThigh], 5.0);
  EXPECT_EQ(e.armature_current_a[kLeftShank], -5.0);
}

TEST_F(SupplyLimitTest, TheDropStaysFarBelowIt) {
  // The drop of Sec. 2.5.2 with the motors holding: the servo's currents at low speed draw
  // a few tens of watts per leg at most.
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  PlantSimulator sim(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  double peak_w = 0;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_TRUE(sim.Tick(pose.motor_setpoints_rad).ok());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      peak_w = std::max(peak_w, LegSupplyPower(*model, sim.state(), sim.EvalForces(), leg));
    }
  }
  EXPECT_LT(peak_w, 0.1 * kLegLimit_w) << "peak leg supply power " << peak_w << " W";
  RecordProperty("peak_leg_supply_power_w", std::to_string(peak_w));
}

}  // namespace
}  // namespace kurmet::plant
