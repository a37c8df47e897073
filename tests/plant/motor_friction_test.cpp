// The motor's Coulomb friction (plant/dc_motor.hpp MotorFrictionTorque), the part of the
// no-load current of Table A.4 that B_m does not cover: its value, its smoothed sign and a
// coast-down against the hand solution.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/dc_motor.hpp"
#include "plant/plant_simulator.hpp"
#include "tests/plant/plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::LoadModel;
using test::RestState;

// Table A.4.
constexpr double kTorqueConstant_nm_a = 0.0276;
constexpr double kNoLoadCurrent_a = 0.422;
constexpr double kNoLoadSpeed_rad_s = 16500 * 2 * std::numbers::pi / 60;
constexpr double kDamping_nm_s_rad = 3.5e-6;
constexpr double kInertia_kg_m2 = 4.73e-6;
// The Coulomb part of the no-load torque: k_t i_0 - B_m w_0 (docs/ARCHITECTURE.md section 5).
constexpr double kCoulomb_nm =
    kTorqueConstant_nm_a * kNoLoadCurrent_a - kDamping_nm_s_rad * kNoLoadSpeed_rad_s;

TEST(MotorFriction, TheNoLoadCurrentLeavesACoulombPartOf5_6mNm) {
  EXPECT_NEAR(kTorqueConstant_nm_a * kNoLoadCurrent_a, 0.01165, 5e-6);
  EXPECT_NEAR(kDamping_nm_s_rad * kNoLoadSpeed_rad_s, 0.00605, 5e-6);
  EXPECT_NEAR(kCoulomb_nm, 0.0056, 5e-5);
  // The default leaves it out (Eq. 2.13 as calibrated in the thesis).
  const auto model = LoadModel();
  EXPECT_EQ(model->parameters.motor.coulomb_friction_nm, 0.0);
  EXPECT_EQ(MotorFrictionTorque(model->motor, 1000.0), 0.0);
  EXPECT_EQ(MotorAcceleration(model->motor, 2.0, 1000.0, 0.01),
            (kTorqueConstant_nm_a * 2.0 - kDamping_nm_s_rad * 1000.0 - 0.01) *
                model->motor.inverse_inertia_kg_m2);
  EXPECT_EQ(model->parameters.motor.torque_constant_nm_a, kTorqueConstant_nm_a);
  EXPECT_EQ(model->parameters.motor.damping_nm_s_rad, kDamping_nm_s_rad);
}

TEST(MotorFriction, SmoothedSignOpposesTheMotion) {
  const auto model =
      LoadModel({"motor.coulomb_friction_nm=0.0056", "motor.coulomb_friction_band_rad_s=2"});
  const MotorConstants& m = model->motor;
  const double tau = 0.0056, band = 2.0;
  EXPECT_EQ(MotorFrictionTorque(m, 0.0), 0.0);
  // u(x) = x / sqrt(1 + x^2) at x = 1, -2 and 10 bands.
  EXPECT_NEAR(MotorFrictionTorque(m, band), tau / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(MotorFrictionTorque(m, -2 * band), -tau * 2 / std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(MotorFrictionTorque(m, 10 * band), tau * 10 / std::sqrt(101.0), 1e-15);
  EXPECT_GT(MotorFrictionTorque(m, 10 * band), 0.995 * tau);
  EXPECT_LT(MotorFrictionTorque(m, 1e4), tau);
  for (double w : {-300.0, -1.0, -1e-3, 1e-3, 1.0, 300.0}) {
    EXPECT_EQ(MotorFrictionTorque(m, -w), -MotorFrictionTorque(m, w)) << w;
    EXPECT_GT(MotorFrictionTorque(m, w) * w, 0.0) << w;  // it only ever dissipates
  }
  // In the motor's torque balance (Eq. 2.13): J w' = k i - B w - tau_c u - tau_gear.
  const double i = 3.0, w = 2 * band, tau_gear = 0.01;
  const double expected =
      (kTorqueConstant_nm_a * i - kDamping_nm_s_rad * w - tau * 2 / std::sqrt(5.0) - tau_gear) /
      kInertia_kg_m2;
  EXPECT_NEAR(MotorAcceleration(m, i, w, tau_gear), expected, 1e-9 * std::abs(expected));
}

TEST(MotorFriction, AFreeMotorCoastsDownLinearlyAndStops) {
  // The link locked, no current, no viscous damping, a weak USEA behind a gearbox so fine
  // (10^4 : 1) that its load at the motor is negligible: only the Coulomb friction acts, so
  // far from standstill w(t) = w0 - (tau_c / J) t, and the motor stops at J w0 / tau_c =
  // 84.5 ms.
  const auto model =
      LoadModel({"motor.coulomb_friction_nm=0.0056", "motor.damping_nm_s_rad=0",
                 "gearbox.ratio=1e4", "gearbox.forward_efficiency=1",
                 "gearbox.backward_efficiency=1", "usea.spring_stiffness_nm_rad=0.1",
                 "usea.hardstop_stiffness_nm_rad=0.1", "usea.pretension_torque_nm=0"});
  const double tau = 0.0056, w0 = 100.0;
  const double deceleration = tau / kInertia_kg_m2;
  StateVector y = RestState(*model, 0.0, 0.2);
  MotorRate(y, kRightThigh) = w0;
  HybridState locked = InitialHybridState(*model);
  for (int j = 0; j < kNumJoints; ++j) locked.joint_locked[j] = true;
  PlantSimulator sim(model, NamedIntegrator("reference"), y, locked);
  // While w stays above 20 bands, |1 - u| < 1.3e-3: the deceleration is within that of
  // tau_c / J, so w is within 1.3e-3 of the loss, i.e. 0.13 rad/s.
  for (int k = 1; k <= 65; ++k) {
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
    const double w = sim.state()[state_index::kMotorRate + kRightThigh];
    EXPECT_NEAR(w, w0 - deceleration * sim.time_s(), 0.13) << "t = " << sim.time_s();
  }
  // Inside the band the friction is a viscous J band / tau_c = 0.84 ms decay: at rest soon
  // after the linear stop.
  while (sim.time_s() < 0.1) ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
  EXPECT_LT(std::abs(sim.state()[state_index::kMotorRate + kRightThigh]), 0.05);
  const double stop_time = kInertia_kg_m2 * w0 / tau;
  EXPECT_NEAR(stop_time, 0.0845, 1e-4);
}

}  // namespace
}  // namespace kurmet::plant
