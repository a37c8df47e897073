// The default integrator's contact step: RK4 takes one 1 ms step per tick while both feet are
// in the air and two 0.5 ms steps while a foot point is on the ground, chosen from the discrete
// state at every restart.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "tests/plant/plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::LoadModel;

// Steps per tick of a drop from 0.60 m: the ticks without a located root and with the same
// contact side at both ends.
void ExpectStepsPerTick(const IntegratorSettings& settings) {
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  PlantSimulator sim(model, settings, pose.state, InitialHybridState(*model));
  int air_ticks = 0, ground_ticks = 0;
  for (long k = 0; k < 600; ++k) {
    const bool grounded_before = sim.Grounded();
    const IntegratorStats before = sim.integrator_stats();
    ASSERT_TRUE(sim.Tick(pose.motor_setpoints_rad).ok());
    const IntegratorStats after = sim.integrator_stats();
    if (after.root_returns != before.root_returns || sim.Grounded() != grounded_before) continue;
    const long steps = after.steps - before.steps;
    if (grounded_before) {
      EXPECT_EQ(steps, 2) << settings.name << ", tick " << k << " on the ground";
      ++ground_ticks;
    } else {
      EXPECT_EQ(steps, 1) << settings.name << ", tick " << k << " in the air";
      ++air_ticks;
    }
  }
  // The drop falls for about 150 ms, then is on the ground for the rest of the 600 ticks.
  EXPECT_GT(air_ticks, 100) << settings.name;
  EXPECT_GT(ground_ticks, 300) << settings.name;
}

TEST(ContactStep, TheDefaultTakesOneStepPerTickInTheAirAndTwoOnTheGround) {
  const IntegratorSettings settings = NamedIntegrator("default");
  EXPECT_EQ(settings.fixed_step_s, 1e-3);
  EXPECT_EQ(settings.ground_substeps, 2);
  ExpectStepsPerTick(settings);
}

TEST(ContactStep, ImexTakesTheContactStepToo) {
  IntegratorSettings settings = NamedIntegrator("imex-ark324-fixed-1ms");
  settings.ground_substeps = 2;
  ExpectStepsPerTick(settings);
}

TEST(ContactStep, InTheAirTheDefaultIsRk4AtOneMillisecondToTheLastBit) {
  // Until the first touchdown both integrate the same 1 ms steps; on the ground they part.
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  PlantSimulator contact(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  PlantSimulator one_ms(model, NamedIntegrator("erk-rk4-fixed-1ms"), pose.state,
                        InitialHybridState(*model));
  long k = 0;
  for (; k < 600 && !contact.Grounded(); ++k) {
    ASSERT_TRUE(contact.Tick(pose.motor_setpoints_rad).ok());
    ASSERT_TRUE(one_ms.Tick(pose.motor_setpoints_rad).ok());
    if (contact.Grounded()) break;
    for (int i = 0; i < kNumStates; ++i) ASSERT_EQ(contact.state()[i], one_ms.state()[i]) << k;
  }
  ASSERT_LT(k, 600) << "the drop should reach the ground";
  EXPECT_GT(k, 100);
  for (int n = 0; n < 20; ++n) {
    ASSERT_TRUE(contact.Tick(pose.motor_setpoints_rad).ok());
    ASSERT_TRUE(one_ms.Tick(pose.motor_setpoints_rad).ok());
  }
  EXPECT_NE(contact.state(), one_ms.state()) << "on the ground the steps differ";
}

TEST(ContactStep, OnlyErkAndImexAtAFixedStepTakeIt) {
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, 0.0, 0.0});
  for (const char* name : {"cvode-bdf", "erk-bs3-adaptive", "euler-0.1ms"}) {
    IntegratorSettings settings = NamedIntegrator(name);
    settings.ground_substeps = 2;
    EXPECT_THROW(PlantSimulator(model, settings, pose.state, InitialHybridState(*model)),
                 std::invalid_argument)
        << name;
  }
  IntegratorSettings none = NamedIntegrator("erk-rk4-fixed-1ms");
  none.ground_substeps = 0;
  EXPECT_THROW(PlantSimulator(model, none, pose.state, InitialHybridState(*model)),
               std::invalid_argument);
}

}  // namespace
}  // namespace kurmet::plant
