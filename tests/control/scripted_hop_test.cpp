// The scripted hop (fixed thrusts) through the one runner on the simulated robot: its top of
// flight is higher than the drop test's and than the height it was released from, because
// only the thrust can inject energy; without thrust it stays below the release height.
#include "control/scripted_hop.hpp"
#include "tests/control/nominal_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "control/drop.hpp"
#include "control/simulated_run.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {
namespace {

using testing::NominalModel;

TEST(ScriptedHop, ReachesAHigherTopOfFlightThanTheDrop) {
  const auto model = NominalModel();
  const auto integrator = plant::NamedIntegrator("default");

  DropController drop(DropSpec{});
  const SimulatedRun dropped = RunOnSimulatedRobot(model, integrator, drop);
  ASSERT_EQ(dropped.run.end, RunResult::End::kCompleted) << dropped.run.message;
  const double drop_tof_m = FirstTofHeight(dropped.true_events);
  ASSERT_TRUE(std::isfinite(drop_tof_m)) << "the drop test has no top of flight";

  const ScriptedHopSpec spec;
  ScriptedHopController hop(spec);
  const SimulatedRun hopped = RunOnSimulatedRobot(model, integrator, hop);
  ASSERT_EQ(hopped.run.end, RunResult::End::kCompleted) << hopped.run.message;
  ASSERT_TRUE(std::isfinite(hop.hop_tof_height_m())) << "the scripted hop never reached a TOF";

  // A passive drop loses energy in every contact; only the thrust can lift the torso above
  // the drop's TOF, let alone above the release height.
  const double hop_tof_m = FirstTofHeight(hopped.true_events);
  EXPECT_GT(hop_tof_m, drop_tof_m);
  EXPECT_GT(hop_tof_m, spec.drop_torso_height_m);

  // The hop went through touchdown, lift-off and TOF, in that order, as the host saw it, and
  // ended after its TOF; the controller reports the host's TOF.
  const auto& events = hopped.run.events;
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events[0].kind, HopEvent::Kind::kTouchdown);
  EXPECT_EQ(events[1].kind, HopEvent::Kind::kLiftoff);
  EXPECT_EQ(events[2].kind, HopEvent::Kind::kTof);
  EXPECT_DOUBLE_EQ(events[2].torso_height_m, hop.hop_tof_height_m());
  EXPECT_LT(hopped.run.t_s, spec.max_duration_s);
  EXPECT_NEAR(hopped.run.t_s, events[2].t_s + spec.after_tof_s, 1.5e-3);
}

// Without thrust the same script is a drop from the touchdown pose: no energy is injected
// and the torso cannot rise above the release height.
TEST(ScriptedHop, WithoutThrustStaysBelowTheReleaseHeight) {
  const auto model = NominalModel();
  ScriptedHopSpec spec;
  spec.thigh_thrust_motor_rad = 0.0;
  spec.shank_thrust_motor_rad = 0.0;
  spec.max_duration_s = 1.5;
  ScriptedHopController hop(spec);
  const SimulatedRun r = RunOnSimulatedRobot(model, plant::NamedIntegrator("default"), hop);
  ASSERT_EQ(r.run.end, RunResult::End::kCompleted) << r.run.message;
  int tofs = 0;
  for (const auto& e : r.true_events) {
    if (e.kind == HopEvent::Kind::kTof) {
      ++tofs;
      EXPECT_LT(e.torso_height_m, spec.drop_torso_height_m);
    }
  }
  EXPECT_GE(tofs, 1) << "the passive bounce should still leave the ground once";
}

TEST(ScriptedHop, BadSpecsNameTheFieldAndItsRange) {
  const auto model = NominalModel();
  ScriptedHopSpec spec;
  EXPECT_TRUE(spec.Check(*model).empty());
  spec.thrust_time_s = 0.0;
  spec.touchdown_deflection_rad = std::nan("");
  const auto problems = spec.Check(*model);
  ASSERT_EQ(problems.size(), 2u) << ::testing::PrintToString(problems);
  EXPECT_EQ(problems[0].rfind("thrust_time_s: 0 is outside the allowed range [0.001, ", 0), 0u)
      << problems[0];
  EXPECT_EQ(problems[1].rfind("touchdown_deflection_rad: nan is outside the allowed range", 0), 0u)
      << problems[1];
  spec = ScriptedHopSpec{};
  spec.drop_torso_height_m = 0.45;  // the touchdown pose reaches 0.48 m below the torso
  const auto low = spec.Check(*model);
  ASSERT_EQ(low.size(), 1u);
  EXPECT_NE(low[0].find("into the ground"), std::string::npos) << low[0];
}

}  // namespace
}  // namespace kurmet::control
