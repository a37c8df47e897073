// The drop test set-up of Sec. 2.5.2: the drop spec's validation and the held pose.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "control/drop.hpp"
#include "drop_run.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::Num;

using control::DropSpec;
using control::HopEvent;
using test::LoadModel;

constexpr double kDeg = std::numbers::pi / 180.0;

bool Mentions(const std::vector<std::string>& problems, const std::string& what) {
  for (const auto& p : problems) {
    if (p.find(what) != std::string::npos) return true;
  }
  return false;
}

TEST(DropSetup, NominalSettingsAreValid) {
  const auto model = LoadModel();
  EXPECT_TRUE(DropSpec{}.Check(*model).empty());
}

TEST(DropSetup, BadSettingsNameTheFieldAndRange) {
  const auto model = LoadModel();
  DropSpec s;
  s.thigh_deg = 100.0;  // beyond the hip limit of 1.232 rad = 70.6 deg
  auto p = s.Check(*model);
  EXPECT_TRUE(Mentions(p, "thigh_deg")) << ::testing::PrintToString(p);
  EXPECT_TRUE(Mentions(p, "allowed range")) << ::testing::PrintToString(p);

  s = DropSpec{};
  s.shank_deg = s.thigh_deg - 5.0;  // knee = shank - thigh = -5 deg < knee_min = 0
  p = s.Check(*model);
  EXPECT_TRUE(Mentions(p, "shank_deg")) << ::testing::PrintToString(p);

  s = DropSpec{};
  s.duration_s = 0.0;
  p = s.Check(*model);
  EXPECT_TRUE(Mentions(p, "duration_s")) << ::testing::PrintToString(p);

  s = DropSpec{};
  s.torso_height_m = 0.45;  // legs 0.49 m long at these angles: the feet would be in the ground
  p = s.Check(*model);
  EXPECT_TRUE(Mentions(p, "torso_height_m")) << ::testing::PrintToString(p);
  EXPECT_TRUE(Mentions(p, "into the ground")) << ::testing::PrintToString(p);

  s = DropSpec{};
  s.thigh_deg = std::nan("");
  p = s.Check(*model);
  EXPECT_TRUE(Mentions(p, "thigh_deg")) << ::testing::PrintToString(p);
}

TEST(DropSetup, HeldPoseGeometry) {
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.6, -10 * kDeg, 10 * kDeg});
  // Eq. C.1 inverted for the elevation; Eq. 2.3-2.4 for the joints.
  EXPECT_NEAR(TorsoHeight(*model, pose.state[kBoomElevation]), 0.6, 1e-12);
  EXPECT_NEAR(pose.state[kRightHip], -10 * kDeg, 1e-15);
  EXPECT_NEAR(pose.state[kRightKnee], 20 * kDeg, 1e-15);
  EXPECT_NEAR(pose.state[kLeftHip] + pose.state[kLeftKnee], 10 * kDeg, 1e-15);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(pose.state[state_index::kJointRate + j], 0.0);
}

TEST(DropSetup, HeldPoseIsStaticWhileTheHolderHoldsTheBoom) {
  // The servo holds the pose against gravity with the boom locked (the holder). MakeHeldPose
  // loads each USEA with the static torque (StaticUseaExtension) and sets the PD's steady
  // error so the current carries it: the load is balanced exactly and the quantised PD only
  // hunts within a few encoder counts q of its setpoint. The links follow the gearbox output
  // through the springs, so they move by a few q / n. (A static imbalance dM, e.g. a wrong
  // efficiency at rest, would sag the legs by dM / K_s: 0.1 N m gives 3 mrad.)
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.6, -10 * kDeg, 10 * kDeg});
  HybridState h = InitialHybridState(*model);
  h.joint_locked[kBoomYaw] = h.joint_locked[kBoomElevation] = true;
  PlantSimulator sim(model, NamedIntegrator("default"), pose.state, h);
  const double q = 2.0 * std::numbers::pi / p.sensors.motor_encoder_counts_per_rev;
  const double bound = 10.0 * q / p.gearbox.ratio;  // 0.25 mrad
  double max_dev = 0;
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(sim.Tick(pose.motor_setpoints_rad).ok());
    for (int j = kRightHip; j <= kLeftKnee; ++j)
      max_dev = std::max(max_dev, std::abs(sim.state()[j] - pose.state[j]));
  }
  EXPECT_LT(max_dev, bound) << "legs drifted " << max_dev << " rad";
  // The servo currents are what holds gravity: non-zero, well inside the amplifier limit.
  for (int a = 0; a < kNumActuators; ++a) {
    EXPECT_LT(std::abs(sim.input().commanded_current_a[a]), p.amplifier.continuous_current_a) << a;
  }
}

TEST(DropSetup, GearboxSmoothingBandDoesNotChangeTheDrop) {
  KURMET_RELEASE_ONLY("every drop test");
  // NOTES.md: smoothing Eq. 2.21 over a band must not change the results that matter. Against
  // a 100 times narrower band (closer to the thesis' switch), the first TOF height of the
  // frictionless drop (a smooth function of the model) moves by less than the 0.5 mm we accept
  // from the production integrator.
  constexpr double kBandEffectTol_m = 0.5e-3;
  const auto tof = [](const std::string& band) -> double {
    const auto model = LoadModel({"gearbox.efficiency_band_motor_rad_s=" + band,
                                  "ground.static_friction=0", "ground.kinetic_friction=0"});
    DropSpec d;
    d.duration_s = 0.9;
    const test::TrueDrop r = test::RunTrueDrop(model, d, NamedIntegrator("reference"));
    EXPECT_TRUE(r.ok) << r.message;
    for (const auto& e : r.events) {
      if (e.kind == HopEvent::Kind::kTof) return e.torso_height_m;
    }
    ADD_FAILURE() << "no TOF with band " << band;
    return NAN;
  };
  const double nominal = tof(Num(LoadModel()->parameters.gearbox.efficiency_band_motor_rad_s));
  const double narrow = tof(Num(LoadModel()->parameters.gearbox.efficiency_band_motor_rad_s / 100));
  EXPECT_NEAR(nominal, narrow, kBandEffectTol_m);
}

}  // namespace
}  // namespace kurmet::plant
