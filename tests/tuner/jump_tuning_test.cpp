// Jump tuning's problem: the baseline (Table 5.1) evaluated as the thesis' figures and
// docs/CONTROL.md §5 report it, its constraints as they stand there, a failed simulation a
// failed evaluation, and the jump file a tuning writes read back to the same values.
#include "tuner/jump_tuning.hpp"

#include <gtest/gtest.h>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {
namespace {

JumpTuningSettings Nominal() {
  JumpTuningSettings s;
  s.model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  s.integrator = plant::NamedIntegrator("default");
  s.hopping = control::LoadHoppingParameters(control::DefaultHoppingConfigPath());
  s.baseline = control::LoadJumpParameters(control::DefaultJumpParametersPath());
  return s;
}

TEST(JumpTuning, TheBaselineIsTable51AsTheFiguresGiveIt) {
  const JumpTuningProblem problem(Nominal());
  ASSERT_EQ(problem.parameter_names().size(), 16u);
  EXPECT_EQ(problem.parameter_names()[6], "primary.thrust_comm_motor_rad");
  const std::vector<double> x = problem.start();
  EXPECT_EQ(x[6], 145.0);  // Table 5.1's primary comm
  EXPECT_EQ(x[8], 0.25);   // its recovery thigh deflection
  const Evaluation e = problem.Evaluate(x, 1);
  ASSERT_TRUE(e.ok) << e.failure;
  // Sec. 5.2: above the 0.75 m of the robot; the knee in its stop (violated, docs §5: about
  // 0.1 rad in), the recovery's TOF above the hopping range (0.682 m > 0.62 m).
  EXPECT_LT(e.objective, -0.75);
  EXPECT_GT(e.constraints[0], 0.05);
  EXPECT_GT(e.constraints[1], 0);  // joint-limit contact, the state machine says too
  EXPECT_LT(e.constraints[2], 0);  // the shank is safe at both lift-offs
  EXPECT_GT(e.constraints[5], 0.03);
}

TEST(JumpTuning, TheShippedTunedJumpIsSafeAndAboveTheIssuesAim) {
  // configs/jump/tuned-nominal.yaml: every constraint satisfied, and the primary jump above
  // the issue's aim of 0.80 m (the thesis hand-tuned 0.75 m on the robot).
  JumpTuningSettings s = Nominal();
  s.baseline = control::LoadJumpParameters(plant::FindConfigFile("jump/tuned-nominal.yaml"));
  const JumpTuningProblem problem(s);
  const Evaluation e = problem.Evaluate(problem.start(), 1);
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_LE(Violation(e), 0.0);
  EXPECT_LT(e.objective, -0.80);
}

TEST(JumpTuning, ADropIntoTheStopIsAFailedEvaluation) {
  JumpTuningSettings s = Nominal();
  // Dropped from 0.80 m onto a knee bent further than Table 5.1's (0.45 rad, not 0.40): the
  // knee more than 0.2 rad into its stop, a controller fault.
  s.baseline.launch_height_m = 0.80;
  s.baseline.primary.touchdown_deflection_rad.shank = 0.45;
  const JumpTuningProblem problem(s);
  const Evaluation e = problem.Evaluate(problem.start(), 1);
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.failure.find("joint limit"), std::string::npos) << e.failure;
  EXPECT_EQ(Violation(e), std::numeric_limits<double>::infinity());
}

TEST(JumpTuning, TheFileATuningWritesReadsBackTheSame) {
  const JumpTuningProblem problem(Nominal());
  std::vector<double> x = problem.start();
  x[6] = 151.123456789012345;
  x[13] = 0.0712345678901234;
  const control::JumpParameters j = problem.ParametersAt(x);
  const control::JumpParameters back = control::ParseJumpParameters(
      control::JumpParametersToYaml(j, "tuned\nfor a test"), "tuned.yaml");
  EXPECT_EQ(back.primary.thrust_comm_motor_rad, x[6]);
  EXPECT_EQ(back.recovery.pre_liftoff_time_s, x[13]);
  EXPECT_EQ(back.crouch.thrust_comm_motor_rad, j.crouch.thrust_comm_motor_rad);
  EXPECT_EQ(back.launch_height_m, j.launch_height_m);
  // The values every jump shares, the jump's own PRE_TOF threshold among them.
  EXPECT_EQ(back.all_jumps.pre_tof_time_s, j.all_jumps.pre_tof_time_s);
  EXPECT_EQ(back.all_jumps.zero_usea_deflection_rad, j.all_jumps.zero_usea_deflection_rad);
  EXPECT_EQ(back.all_jumps.zero_usea_deflection_rad, 0.03);
}

TEST(JumpTuning, SeveralLaunchesCountTheLowestPrimaryAndTheWorstOfEachConstraint) {
  JumpTuningSettings s = Nominal();
  s.launches = {control::JumpLaunch::kDrop, control::JumpLaunch::kGround};
  const JumpTuningProblem both(s);
  // The ground launch's crouch is tuned too, after the primary's and recovery's 16.
  const std::vector<std::string> names = both.parameter_names();
  ASSERT_EQ(names.size(), 24u);
  EXPECT_EQ(names[16], "crouch.touchdown_deflection_rad.thigh");
  EXPECT_EQ(both.start()[22], s.baseline.crouch.thrust_comm_motor_rad);
  const Evaluation e = both.Evaluate(both.start(), 1);
  ASSERT_TRUE(e.ok) << e.failure;
  auto metric = [&](const std::string& name) {
    const double* v = FindMetric(e, name);
    if (v == nullptr) ADD_FAILURE() << "no metric " << name;
    return v != nullptr ? *v : 0.0;
  };
  // Table 5.1 from each launch: above the 0.75 m the thesis measured on the robot (docs/
  // CONTROL.md §5, "Each launch": this plant jumps higher than the robot did).
  EXPECT_GT(metric("primary_height_m.drop"), 0.75);
  EXPECT_GT(metric("primary_height_m.ground"), 0.75);
  // Both launches start the same primary jump from a TOF of 0.55 m (the ground's at
  // +0.012 m/s): their heights differ by millimetres, not centimetres.
  EXPECT_NEAR(metric("primary_height_m.drop"), metric("primary_height_m.ground"), 0.01);
  EXPECT_EQ(metric("primary_height_m"),
            std::min(metric("primary_height_m.drop"), metric("primary_height_m.ground")));
  EXPECT_EQ(e.objective, -metric("primary_height_m"));
  // Each constraint is the worse of the two launches evaluated alone.
  JumpTuningSettings drop = Nominal(), ground = Nominal();
  ground.launches = {control::JumpLaunch::kGround};
  const Evaluation d = JumpTuningProblem(drop).Evaluate(JumpTuningProblem(drop).start(), 1);
  const Evaluation g = JumpTuningProblem(ground).Evaluate(both.start(), 1);
  ASSERT_TRUE(d.ok && g.ok);
  ASSERT_EQ(e.constraints.size(), d.constraints.size());
  for (std::size_t k = 0; k < e.constraints.size(); ++k)
    EXPECT_EQ(e.constraints[k], std::max(d.constraints[k], g.constraints[k])) << k;
  EXPECT_EQ(metric("primary_height_m.drop"), -d.objective);
  EXPECT_EQ(metric("primary_height_m.ground"), -g.objective);
}

TEST(JumpTuning, TheShippedAllLaunchesJumpIsSafeFromEachLaunchAndAboveTheRobots) {
  // configs/jump/tuned-all-launches.yaml: every constraint satisfied from the drop, the
  // ground and out of fuzzy hopping, each primary above the thesis' 0.75 m on the robot.
  JumpTuningSettings s = Nominal();
  s.baseline = control::LoadJumpParameters(plant::FindConfigFile("jump/tuned-all-launches.yaml"));
  s.launches = {control::JumpLaunch::kDrop, control::JumpLaunch::kGround,
                control::JumpLaunch::kHopping};
  s.rulebase = std::make_shared<const control::fuzzy::Rulebase>(
      control::fuzzy::ReadRulebaseFile(plant::FindConfigFile(control::kShippedRulebaseFile)));
  s.adaptation = std::make_shared<const control::fuzzy::Adaptation>(s.rulebase->centres());
  const JumpTuningProblem problem(s);
  const Evaluation e = problem.Evaluate(problem.start(), 1);
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_LE(Violation(e), 0.0);
  EXPECT_LT(e.objective, -0.75);
}

TEST(JumpTuning, LaunchesThatCannotRunAreRefused) {
  JumpTuningSettings s = Nominal();
  s.launches = {};
  EXPECT_THROW(JumpTuningProblem{s}, std::invalid_argument);
  s.launches = {control::JumpLaunch::kDrop, control::JumpLaunch::kDrop};
  EXPECT_THROW(JumpTuningProblem{s}, std::invalid_argument);
  s.launches = {control::JumpLaunch::kHopping};  // no rulebase
  EXPECT_THROW(JumpTuningProblem{s}, std::invalid_argument);
}

}  // namespace
}  // namespace kurmet::tuner
