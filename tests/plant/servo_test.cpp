// The Galil PD position loop and the AZBDC20A8 amplifier limit (App. B, Table A.8).
#include "plant/servo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

// PD output is a couple of products of O(10) numbers.
constexpr double kCurrentTol_a = 1e-12;

class ServoTest : public ::testing::Test {
 protected:
  PlantParameters p = LoadPlantParameters(DefaultPlantConfigPath());
  const PositionLoopParameters& loop = p.position_loop;
  const AmplifierParameters& amp = p.amplifier;
};

TEST_F(ServoTest, FirstSampleIsProportionalOnly) {
  ServoState s;
  const double e = 0.3;
  EXPECT_NEAR(ServoSample(loop, amp, s, 1.0 + e, 1.0), loop.proportional_gain_a_rad * e,
              kCurrentTol_a);
  EXPECT_TRUE(s.has_previous_error);
}

TEST_F(ServoTest, DerivativeIsTheBackwardDifferenceOfTheError) {
  ServoState s;
  const double e1 = 0.30, e2 = 0.31;
  ServoSample(loop, amp, s, e1, 0.0);
  const double expected = loop.proportional_gain_a_rad * e2 +
                          loop.derivative_gain_a_s_rad * (e2 - e1) / loop.servo_period_s;
  ASSERT_LT(std::abs(expected), amp.peak_current_a);  // set-up: below the limit
  EXPECT_NEAR(ServoSample(loop, amp, s, e2, 0.0), expected, kCurrentTol_a);
}

TEST_F(ServoTest, CommandIsClampedToThePeakCurrentFromCold) {
  ServoState s;
  EXPECT_EQ(ServoSample(loop, amp, s, 100.0, 0.0), amp.peak_current_a);
  ServoState t;
  EXPECT_EQ(ServoSample(loop, amp, t, -100.0, 0.0), -amp.peak_current_a);
}

TEST_F(ServoTest, PeakCurrentForExactlyThePeakDurationThenContinuous) {
  // Table A.8: 20 A for at most 2 s, then 12 A. From cold, a saturated loop must deliver the
  // peak for peak_duration_s / servo_period_s samples (2000), then fold back.
  ServoState s;
  const long expected_peak_samples = std::lround(amp.peak_duration_s / loop.servo_period_s);
  long peak_samples = 0;
  long k = 0;
  for (; k < 3 * expected_peak_samples; ++k) {
    const double i = ServoSample(loop, amp, s, 1e3, 0.0);
    if (i == amp.peak_current_a) {
      ++peak_samples;
      ASSERT_EQ(peak_samples, k + 1) << "peak current after a fold-back at sample " << k;
    } else {
      ASSERT_EQ(i, amp.continuous_current_a) << "sample " << k;
    }
  }
  EXPECT_EQ(peak_samples, expected_peak_samples);
  // Running at the continuous current neither heats nor cools: still folded back.
  EXPECT_EQ(AmplifierCurrentLimit(amp, s), amp.continuous_current_a);
}

TEST_F(ServoTest, CoolingRestoresPeakInProportionToTheRest) {
  // After the peak is used up, resting at zero current for T_rest cools the I^2t account by
  // i_cont^2 T_rest, which buys i_cont^2 T_rest / (i_peak^2 - i_cont^2) seconds at the peak.
  ServoState s;
  while (AmplifierCurrentLimit(amp, s) == amp.peak_current_a) ServoSample(loop, amp, s, 1e3, 0.0);
  const int rest_samples = 1000;
  for (int k = 0; k < rest_samples; ++k) {
    s.has_previous_error = false;  // no derivative kick: the setpoint equals the measurement
    ServoSample(loop, amp, s, 0.0, 0.0);
  }
  const double ic2 = amp.continuous_current_a * amp.continuous_current_a;
  const double ip2 = amp.peak_current_a * amp.peak_current_a;
  const double expected = rest_samples * ic2 / (ip2 - ic2);  // 562.5 samples
  long peak = 0;
  while (ServoSample(loop, amp, s, 1e3, 0.0) == amp.peak_current_a) ++peak;
  // The account is checked once per sample, so the last peak sample may straddle the limit.
  EXPECT_NEAR(static_cast<double>(peak), expected, 1.0);
}

TEST_F(ServoTest, HeatNeverGoesNegative) {
  ServoState s;
  for (int k = 0; k < 100; ++k) ServoSample(loop, amp, s, 0.0, 0.0);
  EXPECT_EQ(s.amplifier_heat_a2s, 0.0);
}

TEST_F(ServoTest, EncoderQuantisationRoundsToTheNearestCount) {
  const double counts = p.sensors.motor_encoder_counts_per_rev;
  const double q = 2.0 * std::numbers::pi / counts;
  for (double a : {0.0, 0.4 * q, 0.6 * q, -0.6 * q, 123.456, -77.7}) {
    const double got = QuantizeAngle(a, counts);
    EXPECT_LE(std::abs(got - a), 0.5 * q * (1 + 1e-9));
    EXPECT_NEAR(got / q, std::round(got / q), 1e-6);
  }
}

}  // namespace
}  // namespace kurmet::plant
