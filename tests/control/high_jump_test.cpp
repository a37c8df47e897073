// The high jump (Chapter 5): Table 5.1's file and its validation, the state machine's switch
// to the recovery values at the primary jump's TOF, and the jump from the drop launch on the
// nominal simulated robot against the thesis' figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "control/jump/high_jump.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_config.hpp"
#include "plant/simulated_robot.hpp"
#include "tests/control/nominal_model.hpp"

namespace kurmet::control {
namespace {

using testing::NominalModel;

TEST(JumpParameters, TheShippedFileIsTable51) {
  const JumpParameters j = LoadJumpParameters(DefaultJumpParametersPath());
  EXPECT_EQ(j.launch_height_m, 0.55);
  EXPECT_EQ(j.all_jumps.pre_touchdown_time_s, 0.080);  // Table 3.2
  EXPECT_EQ(j.all_jumps.pre_liftoff_fraction, 0.85);
  EXPECT_EQ(j.all_jumps.pre_liftoff_angle_rad, 0.09);
  EXPECT_EQ(j.all_jumps.pre_tof_time_s, 0.5);  // docs/CONTROL.md §4's choice
  EXPECT_EQ(j.all_jumps.zero_usea_deflection_rad, 0.03);
  EXPECT_EQ(j.primary.touchdown_deflection_rad.thigh, 0.35);
  EXPECT_EQ(j.primary.touchdown_deflection_rad.shank, 0.40);
  EXPECT_EQ(j.primary.hold_time_s.thigh, 0.085);
  EXPECT_EQ(j.primary.hold_time_s.shank, 0.105);
  EXPECT_EQ(j.primary.thrust_time_s, 0.145);
  EXPECT_EQ(j.primary.pre_liftoff_time_s, 0.070);
  EXPECT_EQ(j.primary.thrust_comm_motor_rad, 145.0);
  EXPECT_EQ(j.primary.thrust_diff_motor_rad, 5.0);
  EXPECT_EQ(j.recovery.touchdown_deflection_rad.thigh, 0.25);
  EXPECT_EQ(j.recovery.hold_time_s.shank, 0.0);
  EXPECT_EQ(j.recovery.thrust_time_s, 0.080);
  EXPECT_EQ(j.recovery.thrust_comm_motor_rad, 68.0);
  EXPECT_EQ(j.recovery.thrust_diff_motor_rad, 10.0);
  // Eq. 3.1-3.2: thigh = comm + diff, shank = comm - diff.
  EXPECT_EQ(JumpThrust(j.primary).thigh_motor_rad, 150.0);
  EXPECT_EQ(JumpThrust(j.primary).shank_motor_rad, 140.0);
}

TEST(JumpParameters, ErrorsNameTheFieldAndItsRange) {
  const std::string good =
      "launch_height_m: 0.55\n"
      "all_jumps: {pre_touchdown_time_s: 0.08, pre_liftoff_fraction: 0.85, "
      "pre_liftoff_angle_rad: 0.09, pre_tof_time_s: 0.5, zero_usea_deflection_rad: 0.03}\n"
      "crouch: {touchdown_deflection_rad: {thigh: 0.35, shank: 0.4}, hold_time_s: {thigh: "
      "0.06, shank: 0.06}, thrust_time_s: 0.15, pre_liftoff_time_s: 0.07, "
      "thrust_comm_motor_rad: 76, thrust_diff_motor_rad: 7}\n"
      "primary: {touchdown_deflection_rad: {thigh: 0.35, shank: 0.4}, hold_time_s: {thigh: "
      "0.085, shank: 0.105}, thrust_time_s: 0.145, pre_liftoff_time_s: 0.07, "
      "thrust_comm_motor_rad: 145, thrust_diff_motor_rad: 5}\n";
  const std::string recovery =
      "recovery: {touchdown_deflection_rad: {thigh: 0.25, shank: 0.25}, hold_time_s: {thigh: 0, "
      "shank: 0}, thrust_time_s: 0.08, pre_liftoff_time_s: 0.07, thrust_comm_motor_rad: 68, "
      "thrust_diff_motor_rad: 10}\n";
  EXPECT_NO_THROW(ParseJumpParameters(good + recovery, "t.yaml"));
  const auto error_of = [](const std::string& text) {
    try {
      ParseJumpParameters(text, "t.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Missing: the whole recovery block, each key named.
  const std::string missing = error_of(good);
  EXPECT_NE(missing.find("recovery.thrust_time_s"), std::string::npos) << missing;
  EXPECT_NE(missing.find("recovery.hold_time_s.shank"), std::string::npos) << missing;
  // Out of range and not a number.
  std::string bad = good + recovery;
  EXPECT_NE(missing.find("recovery.thrust_time_s: missing (expected a number, allowed range "
                         "[0.001, 2])"),
            std::string::npos)
      << missing;
  bad.replace(bad.find("0.55"), 4, "0.95");
  const std::string high = error_of(bad);
  EXPECT_NE(high.find("launch_height_m: 0.95 is outside the allowed range [0.5, 0.8]"),
            std::string::npos)
      << high;
  bad = good + recovery;
  bad.replace(bad.find("thrust_comm_motor_rad: 68"), 25, "thrust_comm_motor_rad: .nan");
  const std::string nan = error_of(bad);
  EXPECT_NE(nan.find("recovery.thrust_comm_motor_rad"), std::string::npos) << nan;
  EXPECT_NE(nan.find("[-200, 200]"), std::string::npos) << nan;
  // A shared value out of its range.
  bad = good + recovery;
  bad.replace(bad.find("pre_liftoff_fraction: 0.85"), 26, "pre_liftoff_fraction: 1.50");
  const std::string fraction = error_of(bad);
  EXPECT_NE(
      fraction.find("all_jumps.pre_liftoff_fraction: 1.5 is outside the allowed range [0, 1]"),
      std::string::npos)
      << fraction;
  // A file from before the jump had its own PRE_TOF threshold: the key is named.
  bad = good + recovery;
  bad.replace(bad.find(", zero_usea_deflection_rad: 0.03"), 32, "");
  const std::string threshold = error_of(bad);
  EXPECT_NE(threshold.find("all_jumps.zero_usea_deflection_rad: missing (expected a number, "
                           "allowed range [0.001, 0.5])"),
            std::string::npos)
      << threshold;
  // An unknown key.
  const std::string unknown = error_of(good + recovery + "primary_height: 0.7\n");
  EXPECT_NE(unknown.find("primary_height"), std::string::npos) << unknown;
}

TEST(JumpParameters, TheJumpStateMachineMeasuresDeflectionFromTheVertical) {
  const HoppingParameters hopping = LoadHoppingParameters(DefaultHoppingConfigPath());
  const JumpParameters j = LoadJumpParameters(DefaultJumpParametersPath());
  const StateMachineParameters m = JumpStateMachine(hopping.state_machine, j.all_jumps, j.primary);
  EXPECT_TRUE(m.deflection_from_vertical);
  EXPECT_EQ(m.hold_time_s.shank, 0.105);
  // Table 3.2's values where Table 5.1 gives none, whatever the hopping machine's.
  EXPECT_EQ(m.pre_touchdown_time_s, 0.080);
  EXPECT_EQ(m.pre_liftoff_fraction, 0.85);
  EXPECT_EQ(m.pre_liftoff_angle_rad, 0.09);
  EXPECT_EQ(m.pre_tof_time_s, 0.5);
  EXPECT_EQ(m.zero_usea_deflection_rad, 0.03);  // the jump's, not the hopping machine's 0.045
  EXPECT_NE(hopping.state_machine.zero_usea_deflection_rad, 0.03);
  EXPECT_EQ(m.virtual_leg.height_ref_m, hopping.state_machine.virtual_leg.height_ref_m);
  // Hopping's lag, but not its rule for a deep thrust.
  EXPECT_EQ(m.pre_liftoff_thigh_max_lag_s, hopping.state_machine.pre_liftoff_thigh_max_lag_s);
  EXPECT_LT(hopping.state_machine.pre_liftoff_knee_straight_by_s,
            kPreLiftoffKneeStraightByRange_s.max);
  EXPECT_EQ(m.pre_liftoff_knee_straight_by_s, kPreLiftoffKneeStraightByRange_s.max);
  // Hopping's hop velocity estimator (the shipped file's least-squares slope).
  EXPECT_TRUE(hopping.state_machine.hop_velocity_least_squares);
  EXPECT_EQ(m.hop_velocity_least_squares, hopping.state_machine.hop_velocity_least_squares);
  // Touchdown pose from the vertical whatever the virtual leg: thigh -0.35, shank +0.40.
  const auto model = NominalModel();
  const HoppingStateMachine machine(m, hopping.safety, *model);
  EXPECT_EQ(machine.TouchdownPose(0.1).thigh, -0.35);
  EXPECT_EQ(machine.TouchdownPose(0.1).shank, 0.40);
}

TEST(HighJump, ThePlanOfEachLaunch) {
  using R = JumpRole;
  HighJumpSettings s;
  s.recovery = true;
  EXPECT_EQ(JumpPlan(s), (std::vector<R>{R::kPrimary, R::kRecovery}));
  s.launch = JumpLaunch::kGround;
  EXPECT_EQ(JumpPlan(s), (std::vector<R>{R::kCrouch, R::kPrimary, R::kRecovery}));
  s.launch = JumpLaunch::kHopping;
  s.hops_before = 2;
  s.hops_after = 1;
  EXPECT_EQ(JumpPlan(s), (std::vector<R>{R::kHop, R::kHop, R::kPrimary, R::kRecovery, R::kHop}));
  // Without a recovery the primary jump's TOF (above the rulebase) ends the sequence.
  s.recovery = false;
  EXPECT_EQ(JumpPlan(s), (std::vector<R>{R::kHop, R::kHop, R::kPrimary}));
  s.primary = false;
  EXPECT_TRUE(JumpPlan(s).empty());
  EXPECT_EQ(ParseJumpLaunch("ground"), JumpLaunch::kGround);
  EXPECT_FALSE(ParseJumpLaunch("sideways"));
}

struct JumpRun {
  RunResult run;
  std::vector<JumpRecord> jumps;
  plant::StartPose start;
};

JumpRun Jump(bool recovery, JumpLaunch launch = JumpLaunch::kDrop,
             const std::vector<std::string>& hopping_overrides = {},
             const std::filesystem::path& jump_file = DefaultJumpParametersPath()) {
  const auto model = NominalModel();
  const HoppingParameters hopping =
      LoadHoppingParameters(DefaultHoppingConfigPath(), hopping_overrides);
  const JumpParameters j = LoadJumpParameters(jump_file);
  const fuzzy::Rulebase rulebase =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile(kShippedRulebaseFile));
  const fuzzy::Adaptation none(rulebase.centres());
  HighJumpSettings settings;
  settings.launch = launch;
  settings.recovery = recovery;
  HighJumpController controller(hopping, j, *model, settings, &rulebase, &none);
  plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
  JumpRun r;
  r.start = controller.start_pose();
  r.run = RunController(robot, *model, controller);
  r.jumps = controller.records();
  return r;
}

// The record of the first hop of this role.
const JumpRecord& Of(const JumpRun& r, JumpRole role) {
  for (const JumpRecord& j : r.jumps) {
    if (j.role == role) return j;
  }
  ADD_FAILURE() << "no " << JumpRoleName(role) << " hop";
  static const JumpRecord kNone;
  return kNone;
}

TEST(HighJump, FromTheDropThePrimaryJumpRisesAndTheRecoveryBringsTheRobotDown) {
  const JumpRun r = Jump(true);
  ASSERT_EQ(r.run.end, RunResult::End::kCompleted) << r.run.message;
  ASSERT_EQ(r.jumps.size(), 2u);
  const JumpRecord& primary = r.jumps[0];
  const JumpRecord& recovery = r.jumps[1];
  for (const JumpRecord& j : r.jumps) {
    std::printf(
        "  jump %d: TOF %.4f m, bottom %.3f m, peak %.1f A%s, margins at the bottom hip %.3f "
        "knee %.3f rad, smallest hip %.3f knee %.3f rad%s%s\n",
        j.hop.index, j.hop.height_m, j.hop.bottom_height_m, j.hop.peak_current_a,
        j.hop.current_saturated ? " (saturated)" : "", j.at_bottom.hip_rad, j.at_bottom.knee_rad,
        j.smallest.hip_rad, j.smallest.knee_rad,
        j.hop.joint_limit_contact ? ", joint-limit contact" : "",
        j.hop.shank_unsafe_at_liftoff ? ", shank unsafe at lift-off" : "");
  }
  // Sec. 5.2: 0.75 m on the robot from 0.55 m; this plant loses less energy to the feet's
  // sliding than the thesis' (docs/CONTROL.md: rule 2422), so at least that.
  EXPECT_GT(primary.hop.height_m, 0.75);
  // Its thrust is Table 5.1's.
  EXPECT_EQ(primary.hop.thrust.thigh_motor_rad, 150.0);
  EXPECT_EQ(recovery.hop.thrust.shank_motor_rad, 58.0);
  // The recovery lowers the next TOF (the thesis: by about 15 cm).
  EXPECT_LT(recovery.hop.height_m, primary.hop.height_m - 0.10);
  // Sec. 5.2: at the bottom of the primary jump the joints are "very close to the joint
  // limits": here the knee within 0.15 rad of its flexion stop (either side), the hip inside
  // its range.
  EXPECT_LT(std::abs(primary.at_bottom.knee_rad), 0.15);
  EXPECT_GT(primary.at_bottom.hip_rad, 0.0);
  // The margins (from the potentiometers, here) and the state machine's own joint-limit flag
  // agree: contact exactly when a joint came within the configured margin of a limit.
  const double margin =
      LoadHoppingParameters(DefaultHoppingConfigPath()).safety.joint_limit_margin_rad;
  for (const JumpRecord& j : r.jumps) {
    EXPECT_EQ(j.hop.joint_limit_contact, std::min(j.smallest.hip_rad, j.smallest.knee_rad) < margin)
        << "jump " << j.hop.index;
  }
}

TEST(HighJump, OneControllerRunTwiceStartsAndJumpsTheSameEachTime) {
  // After a run the state machine holds the recovery's values (0.25 / 0.25 rad); the next
  // run must start in the primary's pose (0.35 / 0.40 rad from the vertical) and jump alike.
  const auto model = NominalModel();
  const HoppingParameters hopping = LoadHoppingParameters(DefaultHoppingConfigPath());
  const JumpParameters j = LoadJumpParameters(DefaultJumpParametersPath());
  HighJumpSettings settings;
  settings.recovery = true;
  HighJumpController controller(hopping, j, *model, settings);
  std::vector<double> heights;
  for (int run = 0; run < 2; ++run) {
    const plant::StartPose start = controller.start_pose();
    EXPECT_EQ(start.thigh_rad, -0.35) << "run " << run + 1;
    EXPECT_EQ(start.shank_rad, 0.40) << "run " << run + 1;
    plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
    ASSERT_EQ(RunController(robot, *model, controller).end, RunResult::End::kCompleted);
    ASSERT_EQ(controller.records().size(), 2u);
    heights.push_back(controller.records()[0].hop.height_m);
  }
  EXPECT_EQ(heights[0], heights[1]);
  EXPECT_FALSE(controller.under_way()) << "nothing is under way after the plan is done";
}

TEST(HighJump, WithoutRecoveryTheSequenceEndsAtThePrimaryTof) {
  const JumpRun alone = Jump(false);
  ASSERT_EQ(alone.run.end, RunResult::End::kCompleted) << alone.run.message;
  ASSERT_EQ(alone.jumps.size(), 1u);
  // The same primary jump as with a recovery after it (the recovery values come in at its TOF).
  const JumpRun both = Jump(true);
  ASSERT_FALSE(both.jumps.empty());
  EXPECT_EQ(alone.jumps[0].hop.height_m, both.jumps[0].hop.height_m);
}

TEST(HighJump, FromTheGroundACrouchingJumpLaunchesThePrimaryFromAbout55cm) {
  const JumpRun r = Jump(true, JumpLaunch::kGround);
  ASSERT_EQ(r.run.end, RunResult::End::kCompleted) << r.run.message;
  ASSERT_EQ(r.jumps.size(), 3u);
  // Standing: the feet on the ground in the crouch pose (Table 5.1's primary pose from the
  // vertical), the torso below the legs' reach of 0.25 (cos 0.35 + cos 0.40) m plus the
  // foot (Sec. 2.2.1), i.e. below 0.49 m.
  EXPECT_NEAR(plant::LowestFootPointHeight(*NominalModel(), r.start), 0.0, 1e-6);
  EXPECT_LT(r.start.torso_height_m, 0.25 * (std::cos(0.35) + std::cos(0.40)) + 0.03);
  // Sec. 5.3: "a moderate crouching-jump to push KURMET to around 55 cm".
  const JumpRecord& crouch = Of(r, JumpRole::kCrouch);
  EXPECT_NEAR(crouch.hop.height_m, 0.55, 0.015);
  EXPECT_LT(std::abs(crouch.hop.velocity_m_s), 0.05);
  // Then the primary jump as from the drop (Sec. 5.2: 0.75 m on the robot) and the recovery.
  EXPECT_GT(Of(r, JumpRole::kPrimary).hop.height_m, 0.75);
  EXPECT_LT(Of(r, JumpRole::kRecovery).hop.height_m, Of(r, JumpRole::kPrimary).hop.height_m - 0.10);
}

TEST(HighJump, OutOfHoppingTheJumpsAndBackToHoppingAlwaysTheSame) {
  const JumpRun r = Jump(true, JumpLaunch::kHopping);
  ASSERT_EQ(r.run.end, RunResult::End::kCompleted) << r.run.message;
  const HighJumpSettings s;
  ASSERT_EQ(r.jumps.size(), static_cast<std::size_t>(s.hops_before + 2 + s.hops_after));
  // Fuzzy hopping steers the TOF to the launch height at 0 m/s (Sec. 5.3), the jumps follow.
  const JumpRecord& launch = r.jumps[s.hops_before - 1];
  EXPECT_EQ(launch.role, JumpRole::kHop);
  EXPECT_NEAR(launch.hop.height_m, 0.55, 0.01);
  EXPECT_LT(std::abs(launch.hop.velocity_m_s), 0.05);
  EXPECT_GT(Of(r, JumpRole::kPrimary).hop.height_m, 0.75);
  // The primary jump is the hop after the launch TOF, with Table 5.1's thrust (Eq. 3.1-3.2:
  // 145 + 5, 145 - 5), and the fuzzy hop before it had its own.
  EXPECT_EQ(r.jumps[s.hops_before].role, JumpRole::kPrimary);
  EXPECT_EQ(r.jumps[s.hops_before].hop.thrust.thigh_motor_rad, 150.0);
  EXPECT_EQ(r.jumps[s.hops_before].hop.thrust.shank_motor_rad, 140.0);
  EXPECT_NE(launch.hop.thrust.thigh_motor_rad, 150.0);
  // After the recovery, hopping again, ending inside the hopping range (0.54-0.62 m).
  EXPECT_EQ(r.jumps.back().role, JumpRole::kHop);
  EXPECT_GT(r.jumps.back().hop.height_m, 0.54);
  EXPECT_LT(r.jumps.back().hop.height_m, 0.62);
  // The same sequence twice is the same to the last bit (the issue asks ten times: the
  // figures do that, docs/CONTROL.md §5).
  const JumpRun again = Jump(true, JumpLaunch::kHopping);
  ASSERT_EQ(again.jumps.size(), r.jumps.size());
  for (std::size_t i = 0; i < r.jumps.size(); ++i) {
    EXPECT_EQ(again.jumps[i].hop.height_m, r.jumps[i].hop.height_m) << "hop " << i + 1;
    EXPECT_EQ(again.jumps[i].hop.velocity_m_s, r.jumps[i].hop.velocity_m_s) << "hop " << i + 1;
  }
}

TEST(HighJump, TheRetunedRecoveryLandsInTheHoppingRangeClearOfTheJointLimits) {
  // configs/jump/recovery-retuned.yaml: the hopping range 0.54-0.62 m for the TOF
  // after the recovery, with no joint-limit contact in the recovery jump.
  const JumpRun r =
      Jump(true, JumpLaunch::kDrop, {}, plant::FindConfigFile("jump/recovery-retuned.yaml"));
  ASSERT_EQ(r.run.end, RunResult::End::kCompleted) << r.run.message;
  const JumpRecord& recovery = Of(r, JumpRole::kRecovery);
  EXPECT_GT(recovery.hop.height_m, 0.54);
  EXPECT_LT(recovery.hop.height_m, 0.62);
  EXPECT_FALSE(recovery.hop.joint_limit_contact);
  // The primary jump is Table 5.1's: as high as the shipped file's.
  EXPECT_EQ(Of(r, JumpRole::kPrimary).hop.height_m,
            Of(Jump(true), JumpRole::kPrimary).hop.height_m);
}

TEST(HighJump, AKneeDeepInItsHardStopEndsTheSequence) {
  // The primary jump's knee goes about 0.09 rad into its flexion stop (the test above bounds
  // it by 0.15): with the fault depth below that the sequence ends in the primary jump, after
  // nothing was reported, with a message naming the joint and the limit.
  const JumpRun r = Jump(true, JumpLaunch::kDrop, {"safety.joint_limit_fault_rad=0.05"});
  EXPECT_EQ(r.run.end, RunResult::End::kControllerFault);
  EXPECT_TRUE(r.jumps.empty());
  EXPECT_NE(r.run.message.find("left knee"), std::string::npos) << r.run.message;
  EXPECT_NE(r.run.message.find("safety.joint_limit_fault_rad 0.05"), std::string::npos)
      << r.run.message;
  EXPECT_NE(r.run.message.find("hop 1"), std::string::npos) << r.run.message;
  // The shipped depth lets it through.
  EXPECT_EQ(Jump(true).run.end, RunResult::End::kCompleted);
}

}  // namespace
}  // namespace kurmet::control
