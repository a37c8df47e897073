// DC motor behind a current amplifier and a voltage-limited supply (Eq. 2.11-2.22).
#include "plant/dc_motor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/gearbox.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

// Currents are O(100 A) from two flops: a few ulps.
constexpr double kCurrentTol_a = 1e-12;
// Accelerations are O(1e5 rad/s^2): relative round-off.
constexpr double kAccelRelTol = 1e-12;

class DcMotorTest : public ::testing::Test {
 protected:
  PlantParameters p = LoadPlantParameters(DefaultPlantConfigPath());
  const MotorParameters& m = p.motor;
  const SupplyParameters& s = p.supply;
};

TEST_F(DcMotorTest, CurrentFollowsTheCommandInsideTheVoltageLimit) {
  // Eq. 2.15: |i_c R + k_b w| <= V_max.
  for (double w : {-1000.0, -10.0, 0.0, 10.0, 1000.0}) {
    for (double ic : {-20.0, -3.0, 0.0, 3.0, 20.0}) {
      const double v = ic * m.winding_resistance_ohm + m.back_emf_constant_v_s_rad * w;
      if (std::abs(v) <= s.voltage_v) {
        EXPECT_EQ(ArmatureCurrent(m, s, ic, w), ic) << "w " << w << " ic " << ic;
      }
    }
  }
}

TEST_F(DcMotorTest, VoltageLimitClampsTheCurrent) {
  for (double w : {0.0, 300.0, 1500.0, -800.0}) {
    const double max_a = (s.voltage_v - m.back_emf_constant_v_s_rad * w) / m.winding_resistance_ohm;
    const double min_a =
        (-s.voltage_v - m.back_emf_constant_v_s_rad * w) / m.winding_resistance_ohm;
    EXPECT_NEAR(ArmatureCurrent(m, s, 1e4, w), max_a, kCurrentTol_a);   // Eq. 2.16
    EXPECT_NEAR(ArmatureCurrent(m, s, -1e4, w), min_a, kCurrentTol_a);  // Eq. 2.17
  }
  // At standstill the supply alone could drive V/R = 124 A: far above the amplifier's 20 A.
  EXPECT_NEAR(ArmatureCurrent(m, s, 1e4, 0.0), s.voltage_v / m.winding_resistance_ohm,
              kCurrentTol_a);
  // Above the no-load speed V/k_b the back-EMF exceeds the supply: even a zero command brakes.
  const double w_fast = 1.2 * s.voltage_v / m.back_emf_constant_v_s_rad;
  EXPECT_LT(ArmatureCurrent(m, s, 0.0, w_fast), 0.0);
}

TEST_F(DcMotorTest, AccelerationIsEquation213) {
  const double i = 7.0, w = 250.0, tau_g = 0.05;
  const double expected =
      (m.torque_constant_nm_a * i - m.damping_nm_s_rad * w - tau_g) / m.inertia_kg_m2;
  EXPECT_NEAR(MotorAcceleration(m, i, w, tau_g), expected, kAccelRelTol * std::abs(expected));
}

TEST_F(DcMotorTest, SaturatedMotorIsEquation218) {
  // With k_b = k_tau (Table A.4) and the current at the voltage limit, the motor obeys
  // J w' = k V/R - (B + k^2/R) w - tau_L / (eta n).
  const double k = m.torque_constant_nm_a, R = m.winding_resistance_ohm, V = s.voltage_v;
  ASSERT_EQ(m.back_emf_constant_v_s_rad, k);
  for (double w : {0.0, 200.0, 900.0}) {
    const double tau_L = 3.0;
    const double tau_g = GearboxInputTorque(p.gearbox, tau_L, w);
    const double expected =
        (k * V / R - (m.damping_nm_s_rad + k * k / R) * w - tau_g) / m.inertia_kg_m2;
    const double got = MotorAcceleration(m, ArmatureCurrent(m, s, 1e4, w), w, tau_g);
    EXPECT_NEAR(got, expected, kAccelRelTol * std::abs(expected) + 1e-6);
  }
}

TEST_F(DcMotorTest, TableA4MotorDampingIsSpeedTorqueGradientMinusBackEmf) {
  // Eq. A.1-A.2: B_m = 1 / (4.83 rpm/mNm) - k^2 / R = 3.5e-6 N m s/rad (to the table's digits).
  const double b = 1e-3 / (4.83 * 2.0 * std::numbers::pi / 60.0);
  const double k = m.torque_constant_nm_a;
  EXPECT_NEAR(b - k * k / m.winding_resistance_ohm, m.damping_nm_s_rad, 0.2e-6);
}

}  // namespace
}  // namespace kurmet::plant
