// Hop tuning's problem: its sweep summary against levels worked by hand; Table 3.2's state
// machine's thrust at 0.58 m against the trained rule for that hop (an independent
// procedure: Table 3.4's test hops); the thesis' own observation on theta_defl (Sec. 3.2.2);
// thrusts no leg takes as an infeasible sweep; and a hop job's specs, checks and result file.
#include "tuner/hop_tuning.hpp"

#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <cmath>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "control/hopping/steady_hopping.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "tuner/job_problem.hpp"

namespace kurmet::tuner {
namespace {

/// The nominal plant hopping on Table 3.2's state machine (with its rulebase,
/// control::kTable32RulebaseFile): the machine the thesis tuned by hand, whose stable span
/// these tests describe.
HopTuningSettings NominalHop() {
  HopTuningSettings s;
  s.model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  s.integrator = plant::NamedIntegrator("default");
  s.baseline =
      control::LoadHoppingParameters(plant::FindConfigFile(control::kTable32HoppingConfigFile));
  return s;
}

HopLevel MadeLevel(double comm, double height, bool stable) {
  HopLevel l;
  l.comm_motor_rad = comm;
  l.mean_height_m = height;
  l.stable = stable;
  return l;
}

TEST(HopTuning, TheSweepSummaryIsTheLongestStableRunAndItsInterpolatedThrust) {
  // Stable at 10, then 30-50; the run 30-50 is the longer. 0.58 m lies between 40 (0.575 m)
  // and 50 (0.595 m): 40 + (0.58 - 0.575) / 0.02 x 10 = 42.5.
  const std::vector<HopLevel> levels = {MadeLevel(10, 0.55, true),  MadeLevel(20, 0.56, false),
                                        MadeLevel(30, 0.565, true), MadeLevel(40, 0.575, true),
                                        MadeLevel(50, 0.595, true), MadeLevel(60, 0.60, false)};
  const SweepSummary s = SummariseSweep(levels, 0.58);
  EXPECT_EQ(s.stable_levels, 3);
  EXPECT_DOUBLE_EQ(s.low_m, 0.565);
  EXPECT_DOUBLE_EQ(s.high_m, 0.595);
  EXPECT_NEAR(s.span_m, 0.03, 1e-12);
  EXPECT_NEAR(s.thrust_at_reference_motor_rad, 42.5, 1e-9);
  EXPECT_EQ(s.nearest, 3);
  // A reference outside the run has no thrust; no stable level, no span.
  EXPECT_TRUE(std::isnan(SummariseSweep(levels, 0.60).thrust_at_reference_motor_rad));
  const SweepSummary none = SummariseSweep({MadeLevel(10, 0.55, false)}, 0.58);
  EXPECT_EQ(none.stable_levels, 0);
  EXPECT_EQ(none.span_m, 0.0);
  EXPECT_EQ(none.nearest, -1);
}

TEST(HopTuning, Table32sMachinesThrustAt058MatchesItsTrainedRule) {
  KURMET_RELEASE_ONLY("HopTuningJob.TheResultsHoppingFileLoadsWithTheBestValuesInPlace");
  // The rulebase was trained for Table 3.2's state machine by Table 3.4's test hops; its
  // rule for (0.58 m, 0 m/s, no change) is the common thrust that repeats a hop of 0.58 m.
  // The sweep finds that thrust by hopping in place instead.
  const HopTuningProblem problem(NominalHop());
  const Evaluation e = problem.Evaluate(problem.start(), 1);
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_LE(Violation(e), 0.0);
  const auto rulebase =
      control::fuzzy::ReadRulebaseFile(plant::FindConfigFile(control::kTable32RulebaseFile));
  const double trained =
      control::fuzzy::Infer(rulebase, {0.58, 0.0, 0.0, 0.0}).outputs.thrust_comm_motor_rad;
  const double swept = MetricValue(e, "thrust_at_reference_motor_rad");
  EXPECT_NEAR(swept, trained, 0.1 * trained) << "trained " << trained;
  // Table 4.1's steady hops hold 0.58 m within the 1 cm of Sec. 4.4: the span holds it.
  EXPECT_LT(MetricValue(e, "stable_height_low_m"), 0.58);
  EXPECT_GT(MetricValue(e, "stable_height_high_m"), 0.58);
}

TEST(HopTuning, ASmallerTouchdownDeflectionLosesMoreAtTouchdown) {
  // Sec. 3.2.2, from zero-thrust drops: "as theta_defl becomes smaller ... the second TOF
  // height becomes lower", most of all below 0.2 rad.
  const HopTuningSettings s = NominalHop();
  const auto second_tof = [&](double deflection) {
    control::HoppingParameters p = s.baseline;
    p.state_machine.touchdown_deflection_rad = {deflection, deflection};
    control::SteadyHoppingSettings drop;
    drop.comm_motor_rad = 0;
    drop.velocity_gain_rad_m_s = 0;
    drop.hops = 1;
    const auto run = control::RunSteadyHopping(s.model, s.integrator, p, drop);
    EXPECT_TRUE(run.completed) << run.failure;
    return run.hops.empty() ? 0.0 : run.hops.front().height_m;
  };
  const double stiff = second_tof(0.10), nominal = second_tof(0.26), soft = second_tof(0.35);
  EXPECT_LT(stiff, nominal);
  EXPECT_LT(nominal, soft);
  EXPECT_LT(soft, 0.58);  // nothing gains height without thrust
}

TEST(HopTuning, ThrustsNoLegTakesLeaveNoStableLevel) {
  // Table 3.2's machine touches a joint limit below 30 and from 60 motor rad of common thrust
  // on (docs/CONTROL.md §4, the sweep): at 150 and 200 no level is stable, both constraints
  // fail, and the objective is the penalty's (the largest level).
  HopTuningSettings s = NominalHop();
  s.thrust_levels_motor_rad = {150, 200};
  const HopTuningProblem problem(s);
  const std::vector<HopLevel> levels = problem.Sweep(problem.start());
  ASSERT_EQ(levels.size(), 2u);
  for (const HopLevel& l : levels) {
    EXPECT_FALSE(l.stable);
    EXPECT_FALSE(l.why_unstable.empty());
  }
  const Evaluation e = problem.Evaluate(problem.start(), 1);
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_GT(e.constraints[0], 0);
  EXPECT_EQ(e.constraints[1], 2.0);
  EXPECT_EQ(e.objective, 200.0);
  EXPECT_TRUE(std::isnan(MetricValue(e, "thrust_at_reference_motor_rad")));
}

TEST(HopTuning, TheParametersLandOnTheStateMachineAndBothLegs) {
  const HopTuningProblem problem(NominalHop());
  ASSERT_EQ(problem.parameter_names().size(), 8u);
  const std::vector<double> x = {0.3, 0.09, 0.07, 0.16, 0.8, 0.1, 0.06, 0.4};
  const control::StateMachineParameters m = problem.ParametersAt(x).state_machine;
  EXPECT_EQ(m.touchdown_deflection_rad.thigh, 0.3);
  EXPECT_EQ(m.touchdown_deflection_rad.shank, 0.3);
  EXPECT_EQ(m.pre_touchdown_time_s, 0.09);
  EXPECT_EQ(m.hold_time_s.thigh, 0.07);
  EXPECT_EQ(m.hold_time_s.shank, 0.07);
  EXPECT_EQ(m.thrust_time_s, 0.16);
  EXPECT_EQ(m.pre_liftoff_fraction, 0.8);
  EXPECT_EQ(m.pre_liftoff_angle_rad, 0.1);
  EXPECT_EQ(m.pre_liftoff_time_s, 0.06);
  EXPECT_EQ(m.pre_tof_time_s, 0.4);
  // Table 3.2's values start the search (T_pr_tof: the configured 0.5 s).
  EXPECT_EQ(problem.start(), (std::vector<double>{0.26, 0.08, 0.06, 0.15, 0.85, 0.09, 0.05, 0.5}));
}

JobSpec HopJobSpec() {
  JobSpec spec;
  spec.kind = "hop";
  spec.optimiser.algorithm = "cobyla";
  spec.optimiser.max_evaluations = 4;
  spec.hop.thrust_levels_motor_rad = {50, 60, 70};  // around the shipped machine's 0.58 m
  return spec;
}

TEST(HopTuningJob, BadSpecsNameTheirFieldAndTheAllowedRange) {
  const auto field_of = [](const JobSpec& spec) {
    try {
      CheckJobSpec(spec);
    } catch (const InvalidJob& e) {
      return e.field() + ": " + e.what();
    }
    return std::string("accepted");
  };
  JobSpec s = HopJobSpec();
  EXPECT_EQ(field_of(s), "accepted");
  s.hop.objective = "speed";
  EXPECT_EQ(field_of(s).rfind("objective: ", 0), 0u) << field_of(s);
  s = HopJobSpec();
  s.hop.reference_height_m = std::nan("");
  EXPECT_NE(field_of(s).find("reference_height_m: "), std::string::npos);
  EXPECT_NE(field_of(s).find("[0.45, 0.8] m"), std::string::npos) << field_of(s);
  s.hop.reference_height_m = 0.9;
  EXPECT_NE(field_of(s).find("0.9 is not within [0.45, 0.8] m"), std::string::npos);
  s = HopJobSpec();
  s.hop.thrust_levels_motor_rad = {40, 30};
  EXPECT_NE(field_of(s).find("thrust_levels_motor_rad: the levels must ascend"), std::string::npos);
  s.hop.thrust_levels_motor_rad = {40, 250};
  EXPECT_NE(field_of(s).find("level 2: 250 is not within [0, 200] motor rad"), std::string::npos)
      << field_of(s);
  s.hop.thrust_levels_motor_rad = {40};
  EXPECT_NE(field_of(s).find("1 levels; allowed 2 to 50"), std::string::npos) << field_of(s);
  // A stored spec reads back as it was.
  s = HopJobSpec();
  s.hop.objective = "range";
  s.hop.reference_height_m = 0.6;
  const JobSpec back = JobSpecFromJson(JobSpecToJson(s));
  EXPECT_EQ(back.hop.objective, "range");
  EXPECT_EQ(back.hop.reference_height_m, 0.6);
  EXPECT_EQ(back.hop.thrust_levels_motor_rad, s.hop.thrust_levels_motor_rad);
}

TEST(HopTuningJob, TheResultsHoppingFileLoadsWithTheBestValuesInPlace) {
  const JobProblem jp = MakeJobProblem(HopJobSpec(), {});
  OptimiseResult r;
  r.evaluations = 1;
  r.feasible = true;
  r.best.index = 1;
  r.best.x = {0.3, 0.09, 0.07, 0.16, 0.8, 0.1, 0.06, 0.4};
  r.best.evaluation = jp.problem->Evaluate(jp.problem->start(), 1);
  const nlohmann::json result = JobResult(jp, r);
  ASSERT_TRUE(result.at("baseline_constraints_ok").get<bool>());
  const std::string yaml = result.at("params_yaml").get<std::string>();
  ASSERT_FALSE(yaml.empty());
  EXPECT_EQ(yaml.rfind("# The hopping state machine tuned", 0), 0u);
  const control::HoppingParameters p = control::ParseHoppingParameters(yaml, "params_yaml");
  EXPECT_EQ(p.state_machine.touchdown_deflection_rad.shank, 0.3);
  EXPECT_EQ(p.state_machine.hold_time_s.thigh, 0.07);
  EXPECT_EQ(p.state_machine.pre_tof_time_s, 0.4);
  // What was not tuned is the server's file as it was, comments too.
  const control::HoppingParameters shipped =
      control::LoadHoppingParameters(control::DefaultHoppingConfigPath());
  EXPECT_EQ(p.state_machine.pre_liftoff_shank_factor,
            shipped.state_machine.pre_liftoff_shank_factor);
  EXPECT_EQ(p.adaptation.height_gain_rad_m, shipped.adaptation.height_gain_rad_m);
  EXPECT_NE(yaml.find("# tuned; Table 3.2 T_thr"), std::string::npos);
  // An infeasible best writes no file.
  r.feasible = false;
  EXPECT_EQ(JobResult(jp, r).at("params_yaml").get<std::string>(), "");
}

TEST(HopTuningJob, ABaselineThatDoesNotLoadIsTheRequestsParamsYaml) {
  JobSpec spec = HopJobSpec();
  spec.params_yaml = "state_machine: {}\n";
  try {
    MakeJobProblem(spec, {});
    FAIL() << "accepted";
  } catch (const InvalidJob& e) {
    EXPECT_EQ(e.field(), "params_yaml");
    EXPECT_NE(std::string(e.what()).find("touchdown_deflection_rad"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace kurmet::tuner
