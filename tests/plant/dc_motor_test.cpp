// DC motor behind a current amplifier and a voltage-limited supply (Eq. 2.11-2.22).
#include "plant/dc_motor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

// Table A.4 (Maxon EC-30 Powermax at its nominal 48 V): the figures the motor model must
// reproduce from its parameters.
constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;  // rad/s per rpm
constexpr double kNoLoadSpeed_rpm = 16500.0;
constexpr double kNoLoadCurrent_a = 0.422;
constexpr double kSpeedTorqueGradient_rpm_per_mnm = 4.83;
constexpr double kMechanicalTimeConstant_s = 1.68e-3;  // of the rotor alone
constexpr double kRotorInertia_kg_m2 = 3.33e-6;
// 48 V / 0.386 Ohm.
constexpr double kStallCurrent_a = 124.352;

// Stall current: the table's R has three digits; 1 mA is what the literal above carries.
constexpr double kStallCurrentTol_a = 1e-3;
// Voltages are sums of two products of O(50 V): a few ulps.
constexpr double kVoltageTol_v = 1e-12;
// The gradient is given to three digits (4.83 +- 0.005 rpm/mN m).
constexpr double kGradientTol_rpm_per_mnm = 0.005;
// The no-load speed: the table's k_b and k_tau have three digits (+-0.18 %, 30 rpm) and its
// R and no-load current three more (+-10 rpm).
constexpr double kNoLoadSpeedTol_rpm = 40.0;
// The time constant: three digits in the table (+-0.3 %) and the model's B_m, which the
// datasheet's R J / k^2 leaves out (0.18 %).
constexpr double kTimeConstantRelTol = 5e-3;

class DcMotorTest : public ::testing::Test {
 protected:
  PlantParameters p = LoadPlantParameters(DefaultPlantConfigPath());
  const MotorParameters& m = p.motor;
  const SupplyParameters& s = p.supply;

  /// Motor acceleration with the amplifier commanding far more than the supply can drive
  /// (the current at the voltage limit) against a load torque at the gearbox input.
  double SaturatedAcceleration(const MotorParameters& motor, double w, double load_nm) const {
    return MotorAcceleration(motor, ArmatureCurrent(motor, s, 1e4, w), w, load_nm);
  }

  /// The speed at which the saturated motor runs steadily under load_nm: where its acceleration
  /// vanishes, by bisection between standstill and twice V / k_b.
  double SteadySpeed(double load_nm) const {
    double lo = 0.0, hi = 2.0 * s.voltage_v / m.back_emf_constant_v_s_rad;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (SaturatedAcceleration(m, mid, load_nm) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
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

TEST_F(DcMotorTest, BeyondItsReachTheSupplyDrivesWhatItCan) {
  // Eq. 2.16-2.17: a command the supply cannot follow puts the whole +-48 V across the motor,
  // i R + k_b w = +-V: the current falls with the speed and reverses past the no-load speed.
  for (double w : {0.0, 300.0, 1500.0, -800.0}) {
    for (double sign : {1.0, -1.0}) {
      const double i = ArmatureCurrent(m, s, sign * 1e4, w);
      EXPECT_NEAR(i * m.winding_resistance_ohm + m.back_emf_constant_v_s_rad * w,
                  sign * s.voltage_v, kVoltageTol_v)
          << "w " << w << " command " << sign * 1e4;
    }
  }
  // At standstill the supply alone could drive 124 A: six times the amplifier's 20 A.
  EXPECT_NEAR(ArmatureCurrent(m, s, 1e4, 0.0), kStallCurrent_a, kStallCurrentTol_a);
  // Above the no-load speed V/k_b the back-EMF exceeds the supply: even a zero command brakes.
  const double w_fast = 1.2 * s.voltage_v / m.back_emf_constant_v_s_rad;
  EXPECT_LT(ArmatureCurrent(m, s, 0.0, w_fast), 0.0);
}

TEST_F(DcMotorTest, SaturatedMotorRunsOnTheSpeedTorqueLineOfTableA4) {
  // At the voltage limit the motor's steady speed falls linearly with its load (Eq. 2.18):
  // Table A.4's speed/torque gradient, and at no load its no-load speed. The table measures
  // that speed against the no-load current's friction (k_tau * 0.422 A = 11.6 mN m), which the
  // model leaves out: without it the motor runs that torque's worth faster on the gradient.
  const double w0 = SteadySpeed(0.0), w1 = SteadySpeed(0.1);
  EXPECT_NEAR((w0 - w1) / kRpm / 100.0, kSpeedTorqueGradient_rpm_per_mnm,
              kGradientTol_rpm_per_mnm);  // per mN m: 0.1 N m = 100 mN m
  const double friction_mnm = 1e3 * m.torque_constant_nm_a * kNoLoadCurrent_a;
  EXPECT_NEAR(w0 / kRpm, kNoLoadSpeed_rpm + friction_mnm * kSpeedTorqueGradient_rpm_per_mnm,
              kNoLoadSpeedTol_rpm);
  // Stalled by k V / R (3.4 N m): the line reaches zero speed there.
  EXPECT_NEAR(SteadySpeed(m.torque_constant_nm_a * kStallCurrent_a), 0.0, 0.1);
}

TEST_F(DcMotorTest, SaturatedRotorHasTheMechanicalTimeConstantOfTableA4) {
  // At the voltage limit the rotor's speed relaxes as exp(-t / tau), tau = -1 / (dw'/dw), and
  // Table A.4's 1.68 ms is that of the rotor alone (3.33e-6 kg m^2): R J / k^2.
  MotorParameters rotor = m;
  rotor.inertia_kg_m2 = kRotorInertia_kg_m2;
  const double dw = 10.0, w = 500.0;
  const double slope =
      (SaturatedAcceleration(rotor, w + dw, 0.0) - SaturatedAcceleration(rotor, w - dw, 0.0)) /
      (2.0 * dw);
  EXPECT_NEAR(-1.0 / slope, kMechanicalTimeConstant_s,
              kTimeConstantRelTol * kMechanicalTimeConstant_s);
  // With the gearbox's inertia (J_m = 4.73e-6 kg m^2) it is proportionally longer.
  const double slope_geared =
      (SaturatedAcceleration(m, w + dw, 0.0) - SaturatedAcceleration(m, w - dw, 0.0)) / (2.0 * dw);
  const double geared = kMechanicalTimeConstant_s * m.inertia_kg_m2 / kRotorInertia_kg_m2;
  EXPECT_NEAR(-1.0 / slope_geared, geared, kTimeConstantRelTol * geared);
}

TEST_F(DcMotorTest, TableA4MotorDampingIsSpeedTorqueGradientMinusBackEmf) {
  // Eq. A.1-A.2: B_m = 1 / (4.83 rpm/mNm) - k^2 / R = 3.5e-6 N m s/rad (to the table's digits).
  const double b = 1e-3 / (4.83 * 2.0 * std::numbers::pi / 60.0);
  const double k = m.torque_constant_nm_a;
  EXPECT_NEAR(b - k * k / m.winding_resistance_ohm, m.damping_nm_s_rad, 0.2e-6);
}

}  // namespace
}  // namespace kurmet::plant
