// The scripted hop (fixed thrusts) injects energy: its top of flight is higher than the
// drop test's, and higher than the height it was released from.
#include "control/scripted_hop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "plant/drop_test.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {
namespace {

using plant::HopEvent;

std::shared_ptr<const plant::PlantModel> NominalModel() {
  return std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
}

double FirstTofHeight(const std::vector<HopEvent>& events) {
  for (const auto& e : events) {
    if (e.kind == HopEvent::Kind::kTof) return e.torso_height_m;
  }
  return std::nan("");
}

TEST(ScriptedHop, ReachesAHigherTopOfFlightThanTheDrop) {
  const auto model = NominalModel();
  const auto integrator = plant::NamedIntegrator("default");

  const plant::DropResult drop = plant::RunDrop(model, plant::DropSettings{}, integrator);
  ASSERT_TRUE(drop.status.ok()) << drop.status.message;
  const double drop_tof_m = FirstTofHeight(drop.events);
  ASSERT_TRUE(std::isfinite(drop_tof_m)) << "the drop test has no top of flight";

  const ScriptedHopSettings settings;
  const ScriptedHopResult hop = RunScriptedHop(model, settings, integrator);
  ASSERT_TRUE(hop.status.ok()) << hop.status.message;
  ASSERT_TRUE(std::isfinite(hop.hop_tof_height_m)) << "the scripted hop never reached a TOF";

  // A passive drop loses energy in every contact; only the thrust can lift the torso above
  // the drop's TOF, let alone above the release height.
  EXPECT_GT(hop.hop_tof_height_m, drop_tof_m);
  EXPECT_GT(hop.hop_tof_height_m, settings.drop_torso_height_m);

  // The hop went through touchdown, lift-off and TOF, in that order, and ended after its TOF.
  ASSERT_GE(hop.events.size(), 3u);
  EXPECT_EQ(hop.events[0].kind, HopEvent::Kind::kTouchdown);
  EXPECT_EQ(hop.events[1].kind, HopEvent::Kind::kLiftoff);
  EXPECT_EQ(hop.events[2].kind, HopEvent::Kind::kTof);
  EXPECT_DOUBLE_EQ(hop.events[2].torso_height_m, hop.hop_tof_height_m);
  EXPECT_LT(hop.simulated_s, settings.max_duration_s);
}

// Without thrust the same script is a drop from the touchdown pose: no energy is injected
// and the torso cannot rise above the release height.
TEST(ScriptedHop, WithoutThrustStaysBelowTheReleaseHeight) {
  const auto model = NominalModel();
  ScriptedHopSettings settings;
  settings.thigh_thrust_motor_rad = 0.0;
  settings.shank_thrust_motor_rad = 0.0;
  settings.max_duration_s = 1.5;
  const ScriptedHopResult hop = RunScriptedHop(model, settings, plant::NamedIntegrator("default"));
  ASSERT_TRUE(hop.status.ok()) << hop.status.message;
  int tofs = 0;
  for (const auto& e : hop.events) {
    if (e.kind == HopEvent::Kind::kTof) {
      ++tofs;
      EXPECT_LT(e.torso_height_m, settings.drop_torso_height_m);
    }
  }
  EXPECT_GE(tofs, 1) << "the passive bounce should still leave the ground once";
}

}  // namespace
}  // namespace kurmet::control
