// Gearbox efficiency (Eq. 2.14, 2.21) with the smoothing band of NOTES.md.
#include "plant/gearbox.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

// "Far from the band": this many bands away, the algebraic sigmoid's tail 1 - u = 1/(2x^2)
// is 5e-9.
constexpr double kFarBands = 1e4;
// Relative tolerance against the thesis values there: the tail (5e-9) times
// max(1/eta_f - 1, 1 - eta_b) / min(1/eta_f, eta_b) < 1, plus round-off.
constexpr double kFarRelTol = 1e-8;

class GearboxTest : public ::testing::Test {
 protected:
  GearboxParameters g = LoadPlantParameters(DefaultPlantConfigPath()).gearbox;
  double band() const { return g.efficiency_band_motor_rad_s; }
};

TEST_F(GearboxTest, ForwardDriveFarFromTheBandUsesEtaF) {
  // Motor drives the load: motor rate and load torque have the same sign (Eq. 2.21).
  for (double sign : {+1.0, -1.0}) {
    const double tau = sign * 12.5, w = sign * kFarBands * band();
    const double expected = tau / (g.forward_efficiency * g.ratio);  // Eq. 2.14, eta = eta_f
    EXPECT_NEAR(GearboxInputTorque(g, tau, w), expected, kFarRelTol * std::abs(expected));
    EXPECT_NEAR(GearboxTorqueRatio(g, tau, w), 1.0 / g.forward_efficiency, kFarRelTol);
  }
}

TEST_F(GearboxTest, BackwardDriveFarFromTheBandUsesOneOverEtaB) {
  // Load drives the motor: opposite signs; Eq. 2.21 eta = 1/eta_b, so tau_m = tau_L eta_b / n.
  for (double sign : {+1.0, -1.0}) {
    const double tau = sign * 12.5, w = -sign * kFarBands * band();
    const double expected = tau * g.backward_efficiency / g.ratio;
    EXPECT_NEAR(GearboxInputTorque(g, tau, w), expected, kFarRelTol * std::abs(expected));
    EXPECT_NEAR(GearboxTorqueRatio(g, tau, w), g.backward_efficiency, kFarRelTol);
  }
}

TEST_F(GearboxTest, ThesisValuesAreTheNominalOnes) {
  EXPECT_EQ(g.forward_efficiency, 0.72);   // Table A.5
  EXPECT_EQ(g.backward_efficiency, 0.55);  // Table A.5 / Sec. 2.5.1
  EXPECT_EQ(g.ratio, 126.0);
}

TEST_F(GearboxTest, ContinuousInMotorRateAcrossTheBand) {
  // The blend's slope du/dw is at most 1 / band, so between samples dw apart the torque may
  // change by at most |tau| / n * max(1/eta_f - 1, 1 - eta_b) * dw / band (plus round-off).
  const double tau = 20.0, dw = 1e-4 * band();
  const double lipschitz = tau / g.ratio *
                           std::max(1.0 / g.forward_efficiency - 1.0, 1.0 - g.backward_efficiency) /
                           band();
  double previous = GearboxInputTorque(g, tau, -5.0 * band());
  double max_step = 0.0;
  for (double w = -5.0 * band() + dw; w <= 5.0 * band(); w += dw) {
    const double t = GearboxInputTorque(g, tau, w);
    max_step = std::max(max_step, std::abs(t - previous));
    previous = t;
  }
  EXPECT_LE(max_step, lipschitz * dw * (1.0 + 1e-6) + 1e-15);
  // It does travel from the backward to the forward value.
  EXPECT_LT(GearboxInputTorque(g, tau, -5.0 * band()), GearboxInputTorque(g, tau, 5.0 * band()));
}

TEST_F(GearboxTest, ContinuousInLoadTorqueThroughZero) {
  // Direction switches with the sign of the load, but the torque is proportional to the load,
  // so it is zero at zero load from both sides.
  for (double w : {-3.0, -0.1, 0.0, 0.1, 3.0}) {
    EXPECT_EQ(GearboxInputTorque(g, 0.0, w), 0.0);
    const double eps = 1e-9;
    EXPECT_LE(std::abs(GearboxInputTorque(g, eps, w)), eps / g.ratio * 2.0);
    EXPECT_LE(std::abs(GearboxInputTorque(g, -eps, w)), eps / g.ratio * 2.0);
  }
}

TEST_F(GearboxTest, NeverDeliversMorePowerThanItReceives) {
  // The motor puts tau_m w into the gearbox; the gearbox puts tau_L w / n into the USEA.
  // Losses (tau_L w / n)(tau_m n / tau_L - 1) must be >= 0 at every speed, in the band too.
  double worst = 0, worst_w = 0;
  for (double tau : {-20.0, -1.0, 1.0, 20.0}) {
    for (double w = -5.0 * band(); w <= 5.0 * band(); w += 1e-3 * band()) {
      const double loss = GearboxInputTorque(g, tau, w) * w - tau * w / g.ratio;
      if (loss < worst) {
        worst = loss;
        worst_w = w;
      }
    }
  }
  // Round-off of products of O(20 / 126 * 5) numbers.
  EXPECT_GE(worst, -1e-15) << "the gearbox generates " << -worst << " W at motor speed " << worst_w
                           << " rad/s";
}

TEST_F(GearboxTest, AtRestTheGearIsLossless) {
  EXPECT_DOUBLE_EQ(GearboxTorqueRatio(g, 5.0, 0.0), 1.0);
  EXPECT_NEAR(GearboxInputTorque(g, 5.0, 0.0), 5.0 / g.ratio, 1e-15);
}

TEST_F(GearboxTest, LosslessGearboxIsJustTheRatio) {
  GearboxParameters lossless = g;
  lossless.forward_efficiency = lossless.backward_efficiency = 1.0;
  for (double w : {-100.0, -0.3, 0.0, 0.3, 100.0}) {
    EXPECT_NEAR(GearboxInputTorque(lossless, 7.0, w), 7.0 / g.ratio, 1e-15);
  }
}

}  // namespace
}  // namespace kurmet::plant
