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

bool Grounded(const PlantSimulator& s) {
  for (const ContactPointState& c : s.hybrid().contact) {
    if (c.mode != ContactMode::kAir) return true;
  }
  return false;
}

TEST(ContactStep, TheDefaultTakesOneStepPerTickInTheAirAndTwoOnTheGround) {
  const IntegratorSettings settings = NamedIntegrator("default");
  EXPECT_EQ(settings.fixed_step_s, 1e-3);
  EXPECT_EQ(settings.contact_step_s, 0.5e-3);
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  PlantSimulator sim(model, settings, pose.state, InitialHybridState(*model));
  int air_ticks = 0, ground_ticks = 0;
  for (long k = 0; k < 600; ++k) {
    const bool grounded_before = Grounded(sim);
    const IntegratorStats before = sim.integrator_stats();
    ASSERT_TRUE(sim.Tick(pose.motor_setpoints_rad).ok());
    const IntegratorStats after = sim.integrator_stats();
    // Ticks without a located root and with the same contact side at both ends.
    if (after.root_returns != before.root_returns || Grounded(sim) != grounded_before) continue;
    const long steps = after.steps - before.steps;
    if (grounded_before) {
      EXPECT_EQ(steps, 2) << "tick " << k << " on the ground";
      ++ground_ticks;
    } else {
      EXPECT_EQ(steps, 1) << "tick " << k << " in the air";
      ++air_ticks;
    }
  }
  // The drop from 0.60 m falls for about 150 ms, then stands.
  EXPECT_GT(air_ticks, 100);
  EXPECT_GT(ground_ticks, 300);
}

TEST(ContactStep, OnlyMethodsWithAFixedStepTakeIt) {
  IntegratorSettings settings = NamedIntegrator("cvode-bdf");
  settings.contact_step_s = 0.5e-3;
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, 0.0, 0.0});
  EXPECT_THROW(PlantSimulator(model, settings, pose.state, InitialHybridState(*model)),
               std::invalid_argument);
  settings = NamedIntegrator("erk-bs3-adaptive");
  settings.contact_step_s = 0.5e-3;
  EXPECT_THROW(PlantSimulator(model, settings, pose.state, InitialHybridState(*model)),
               std::invalid_argument);
}

}  // namespace
}  // namespace kurmet::plant
