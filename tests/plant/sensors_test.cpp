// Sensors as the host sees them (Sec. 2.2.2) and the torso height of App. C.
#include "plant/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "plant/simulated_robot.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::LoadModel;
using test::RestState;

class SensorsTest : public ::testing::Test {
 protected:
  std::shared_ptr<const PlantModel> model = LoadModel();
  const SensorParameters& s = model->parameters.sensors;

  SensorReadings Encode(const StateVector& y) {
    PlantEvaluation eval;
    CalcForces(*model, InitialHybridState(*model), PlantInput{}, y, eval);
    return EncodeSensors(*model, 0.0, y, eval);
  }
};

TEST_F(SensorsTest, EncoderCountsRoundTrip) {
  for (double cpr : {s.motor_encoder_counts_per_rev, s.boom_encoder_counts_per_rev, 1000.0}) {
    for (std::int64_t n : {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, std::int64_t{4999},
                           std::int64_t{-123456}, std::int64_t{98765432}}) {
      EXPECT_EQ(AngleToCounts(CountsToAngle(n, cpr), cpr), n) << cpr;
    }
    const double q = 2.0 * std::numbers::pi / cpr;
    for (double a = -20.0; a < 20.0; a += 0.0137) {
      // Rounding to the nearest count: within half a count (plus round-off of a / q).
      EXPECT_LE(std::abs(CountsToAngle(AngleToCounts(a, cpr), cpr) - a), 0.5 * q * (1 + 1e-9));
    }
  }
}

TEST_F(SensorsTest, MotorAndBoomEncoders) {
  StateVector y = RestState(*model, 0.31, 0.07);
  MotorAngle(y, kLeftShank) = -812.345;
  const DecodedSensors d = DecodeSensors(*model, Encode(y));
  const double qm = 2.0 * std::numbers::pi / s.motor_encoder_counts_per_rev;
  const double qb = 2.0 * std::numbers::pi / s.boom_encoder_counts_per_rev;
  EXPECT_LE(std::abs(d.motor_angle_rad[kLeftShank] - (-812.345)), 0.5 * qm * (1 + 1e-9));
  EXPECT_LE(std::abs(d.boom_yaw_rad - 0.31), 0.5 * qb * (1 + 1e-9));
  // theta_B2 = elevation + pi/2 (App. C: theta_B2 = pi/2 when the boom is level).
  EXPECT_LE(std::abs(d.boom_pitch_rad - (0.07 + 0.5 * std::numbers::pi)), 0.5 * qb * (1 + 1e-9));
  EXPECT_LE(std::abs(d.torso_pitch_rad - model->parameters.torso.locked_pitch_rad), 0.5 * qb);
}

TEST_F(SensorsTest, PotentiometersThroughTheAdcWithinOneLsb) {
  const double lsb_v = (s.adc_max_v - s.adc_min_v) / (std::pow(2.0, s.adc_bits) - 1.0);
  const double lsb_rad = lsb_v / s.potentiometer_v_per_rad;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> hip(-1.2, 1.2), knee(0.0, 2.1);
  for (int i = 0; i < 500; ++i) {
    const std::array<double, 4> q = {hip(rng), knee(rng), hip(rng), knee(rng)};
    const StateVector y = RestState(*model, 0.0, 0.1, q);
    const DecodedSensors d = DecodeSensors(*model, Encode(y));
    for (int j = 0; j < 4; ++j) EXPECT_LE(std::abs(d.joint_angle_rad[j] - q[j]), lsb_rad) << j;
  }
}

// The 12-bit ADC over ±10 V by hand: code = round((v + 10) / 20 * 4095), saturated.
TEST_F(SensorsTest, AdcCodesByHand) {
  ASSERT_EQ(s.adc_bits, 12);
  EXPECT_EQ(ToAdc(s, -10.0), 0);
  EXPECT_EQ(ToAdc(s, 0.0), 2048);  // 2047.5 rounds up
  EXPECT_EQ(ToAdc(s, 2.0), 2457);
  EXPECT_EQ(ToAdc(s, 10.0), 4095);
  EXPECT_EQ(ToAdc(s, 12.0), 4095);
  EXPECT_EQ(ToAdc(s, -50.0), 0);
}

TEST_F(SensorsTest, TorsoHeightIsAppendixC) {
  // Eq. C.1 with s = 0.5 m, L = 2.08 m (NOTES.md), l = 0.18 m: h = s + (L + l/2) sin(theta_B2 -
  // pi/2).
  const auto& p = model->parameters;
  const double radius = p.boom.pivot_to_torso_frame_m + 0.5 * p.torso.width_m;
  EXPECT_NEAR(radius, 2.17, 1e-12);
  const double qb = 2.0 * std::numbers::pi / s.boom_encoder_counts_per_rev;
  for (double e : {-0.05, 0.0, 0.0123, 0.05, 0.2}) {
    const double h = p.boom.pivot_height_m + radius * std::sin(e);
    EXPECT_NEAR(TorsoHeight(*model, e), h, 1e-15);
    // Decoded from the boom pitch encoder: within half a count of arc at the torso.
    const DecodedSensors d = DecodeSensors(*model, Encode(RestState(*model, 0.0, e)));
    EXPECT_NEAR(d.torso_height_m, h, 0.5 * qb * radius);
    // Eq. C.2: v = (L + l/2) cos(theta_B2 - pi/2) yaw rate.
    EXPECT_NEAR(TorsoHorizontalVelocity(*model, e, 0.7), radius * std::cos(e) * 0.7, 1e-15);
  }
  // Level boom, legs straight: the torso is 0.5 m up (Sec. 2.2.1).
  EXPECT_NEAR(TorsoHeight(*model, 0.0), 0.5, 1e-15);
}

TEST_F(SensorsTest, ContactSwitchThreshold) {
  const StateVector y = RestState(*model, 0.0, 0.1);
  PlantEvaluation eval;
  CalcForces(*model, InitialHybridState(*model), PlantInput{}, y, eval);
  const double th = s.contact_switch_threshold_n;
  eval.foot_force_W_n[kRightLeg] = Eigen::Vector3d(3.0, 0.0, th + 1e-6);
  eval.foot_force_W_n[kLeftLeg] = Eigen::Vector3d(0.0, 0.0, th - 1e-6);
  SensorReadings r = EncodeSensors(*model, 0.0, y, eval);
  EXPECT_TRUE(r.foot_contact[kRightLeg]);
  EXPECT_FALSE(r.foot_contact[kLeftLeg]);
  // A large tangential force with a small normal one does not close the switch.
  eval.foot_force_W_n[kRightLeg] = Eigen::Vector3d(100.0, 100.0, 0.5 * th);
  r = EncodeSensors(*model, 0.0, y, eval);
  EXPECT_FALSE(r.foot_contact[kRightLeg]);
}

TEST_F(SensorsTest, SimulatedRobotSwitchesCloseOnTheGroundAndOpenInTheAir) {
  // Feet 2 mm into the ground (tip penetration 2.08 m * 1 mrad for the right foot): each tip
  // point alone carries 17500 N/m * 2 mm = 35 N > the 5 N threshold.
  SimulatedRobot standing(model, NamedIntegrator("default"), RestState(*model, 0.0, -1e-3),
                          InitialHybridState(*model));
  const SensorReadings on = standing.Read();
  EXPECT_TRUE(on.foot_contact[kRightLeg]);
  EXPECT_TRUE(on.foot_contact[kLeftLeg]);
  SimulatedRobot flying(model, NamedIntegrator("default"), RestState(*model, 0.0, 0.1),
                        InitialHybridState(*model));
  const SensorReadings off = flying.Read();
  EXPECT_FALSE(off.foot_contact[kRightLeg]);
  EXPECT_FALSE(off.foot_contact[kLeftLeg]);
  EXPECT_EQ(flying.backend(), "sim");
  EXPECT_DOUBLE_EQ(flying.control_period_s(), model->parameters.integration.control_period_s);
}

TEST_F(SensorsTest, SimulatedRobotRefusesNonFiniteSetpoints) {
  SimulatedRobot robot(model, NamedIntegrator("default"), RestState(*model, 0.0, 0.1),
                       InitialHybridState(*model));
  MotorCommand bad;
  bad.motor_setpoint_rad[kRightShank] = std::nan("");
  const double t0 = robot.simulator().time_s();
  const RobotStatus st = robot.Write(bad);
  EXPECT_FALSE(st.ok);
  EXPECT_FALSE(st.message.empty());
  // The refused tick still ran, with the motors holding instead of driving.
  EXPECT_DOUBLE_EQ(robot.simulator().time_s(), t0 + robot.control_period_s());
  // Holding: the next command is still accepted.
  MotorCommand hold;
  for (int a = 0; a < kNumMotors; ++a)
    hold.motor_setpoint_rad[a] = robot.simulator().state()[state_index::kMotorAngle + a];
  EXPECT_TRUE(robot.Write(hold).ok);
}

TEST_F(SensorsTest, HoldMotorsKeepsTheMotorsWhereTheyStopped) {
  SimulatedRobot robot(model, NamedIntegrator("default"), RestState(*model, 0.0, 0.1),
                       InitialHybridState(*model));
  std::array<double, kNumMotors> start{};
  for (int a = 0; a < kNumMotors; ++a)
    start[a] = robot.simulator().state()[state_index::kMotorAngle + a];
  // Half a second of holding in flight: the PD keeps each motor within a few encoder counts
  // of where it was (the legs' weight loads them through the USEA springs).
  const double tolerance_rad =
      10 * 2 * std::numbers::pi / model->parameters.sensors.motor_encoder_counts_per_rev;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(robot.HoldMotors().ok);
  for (int a = 0; a < kNumMotors; ++a) {
    EXPECT_NEAR(robot.simulator().state()[state_index::kMotorAngle + a], start[a], tolerance_rad)
        << a;
  }
}

}  // namespace
}  // namespace kurmet::plant
