// A copied simulation goes on bit for bit as the original does, with every fixed-step
// integrator: the training continues a copy of one run for each test hop of a rule
// (control/hopping/test_hop.hpp), which is exact only if a copy misses nothing (the servo's
// previous error and heat, the contact points' modes and anchors, the force cache).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <string>

#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "plant/simulated_robot.hpp"
#include "tests/plant/plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::LoadModel;

/// Setpoints that keep changing: the held pose's, each motor swinging by a few motor rad,
/// so that the servo's memory and the contact modes are exercised after the copy.
std::array<double, kNumActuators> Setpoints(const HeldPose& pose, long tick) {
  std::array<double, kNumActuators> s = pose.motor_setpoints_rad;
  for (int m = 0; m < kNumActuators; ++m) {
    s[m] += 3.0 * std::sin(0.02 * static_cast<double>(tick) + m);
  }
  return s;
}

void ExpectSameSimulation(const PlantSimulator& a, const PlantSimulator& b, long tick) {
  EXPECT_EQ(a.tick_count(), b.tick_count());
  for (int i = 0; i < kNumStates; ++i) EXPECT_EQ(a.state()[i], b.state()[i]) << tick << " " << i;
  ASSERT_EQ(a.hybrid().contact.size(), b.hybrid().contact.size());
  for (std::size_t c = 0; c < a.hybrid().contact.size(); ++c) {
    EXPECT_EQ(a.hybrid().contact[c].mode, b.hybrid().contact[c].mode) << tick << " point " << c;
    EXPECT_EQ(a.hybrid().contact[c].anchor_m, b.hybrid().contact[c].anchor_m) << tick;
  }
  for (int m = 0; m < kNumActuators; ++m) {
    EXPECT_EQ(a.servo()[m].previous_error_rad, b.servo()[m].previous_error_rad) << tick << " " << m;
    EXPECT_EQ(a.servo()[m].amplifier_heat_a2s, b.servo()[m].amplifier_heat_a2s) << tick << " " << m;
  }
}

class SimulatorCopy : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulatorCopy, ACopyGoesOnBitForBitAsTheOriginal) {
  const auto model = LoadModel();
  const IntegratorSettings integrator = NamedIntegrator(GetParam());
  ASSERT_TRUE(IsFixedStep(integrator));
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  bool touched_down = false;
  // Copies in the fall, at about the touchdown and in the stance, each run 300 ticks on.
  for (const long copy_at : {100L, 250L, 400L}) {
    PlantSimulator original(model, integrator, pose.state, InitialHybridState(*model));
    while (original.tick_count() < copy_at) {
      ASSERT_TRUE(original.Tick(Setpoints(pose, original.tick_count())).ok());
    }
    PlantSimulator copy(original);
    PlantSimulator reference(original);
    for (long k = 0; k < 300; ++k) {
      ASSERT_TRUE(copy.Tick(Setpoints(pose, copy.tick_count())).ok());
      ASSERT_TRUE(reference.Tick(Setpoints(pose, reference.tick_count())).ok());
    }
    // The original, left at the copy's tick, is untouched by its copies: it goes on as they did.
    EXPECT_EQ(original.tick_count(), copy_at);
    for (long k = 0; k < 300; ++k) {
      ASSERT_TRUE(original.Tick(Setpoints(pose, original.tick_count())).ok());
    }
    ExpectSameSimulation(original, copy, copy_at);
    ExpectSameSimulation(reference, copy, copy_at);
    touched_down = touched_down || original.Grounded();
  }
  EXPECT_TRUE(touched_down) << "the run should have reached the ground";
}

INSTANTIATE_TEST_SUITE_P(FixedStepIntegrators, SimulatorCopy,
                         ::testing::Values("erk-rk4-fixed-1ms", "erk-rk4-fixed-0.5ms", "default",
                                           "erk-zonneveld-fixed-0.25ms", "imex-ark324-fixed-1ms",
                                           "euler-0.1ms"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(SimulatorCopyOfARobot, ReadsAsTheOriginalAfterTheSameCommands) {
  const auto model = LoadModel();
  SimulatedRobot original(model, NamedIntegrator("default"));
  MotorCommand holding;
  ASSERT_TRUE(original.Prepare(StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180}, &holding).ok);
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  MotorCommand command = holding;
  for (long k = 0; k < 200; ++k) {
    command.motor_setpoint_rad = Setpoints(pose, k);
    ASSERT_TRUE(original.Write(command).ok);
  }
  SimulatedRobot copy(original);
  for (long k = 200; k < 500; ++k) {
    command.motor_setpoint_rad = Setpoints(pose, k);
    ASSERT_TRUE(original.Write(command).ok);
    ASSERT_TRUE(copy.Write(command).ok);
    const SensorReadings a = original.Read();
    const SensorReadings b = copy.Read();
    ASSERT_EQ(a.t_s, b.t_s);
    ASSERT_EQ(a.motor_counts, b.motor_counts) << k;
    ASSERT_EQ(a.boom_yaw_counts, b.boom_yaw_counts) << k;
    ASSERT_EQ(a.boom_pitch_counts, b.boom_pitch_counts) << k;
    ASSERT_EQ(a.joint_potentiometer_adc, b.joint_potentiometer_adc) << k;
    ASSERT_EQ(a.foot_contact, b.foot_contact) << k;
  }
  ExpectSameSimulation(original.simulator(), copy.simulator(), 500);
}

}  // namespace
}  // namespace kurmet::plant
