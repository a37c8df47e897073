// Fuzzy-controlled hopping with the shipped rulebase on the nominal simulated robot, the
// profile files' validation and the training's independence of the thread count.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/hopping/rulebase_training.hpp"
#include "control/hopping/test_hop.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_yaml_edit.hpp"
#include "plant/simulated_robot.hpp"
#include "tests/control/fuzzy_test_support.hpp"
#include "tests/control/nominal_model.hpp"

namespace kurmet::control {
namespace {

using fuzzy::testing::Has;
using testing::NominalModel;

/// A profile hopped twice with the shipped configuration and rulebase, adaptation on, the
/// second run from the first's adaptation (as the thesis measured Table 4.2, and as the range
/// figure hops each cell).
struct TwoAdaptedRuns {
  RunResult first, second;
  std::vector<HopRecord> hops;  // the second run's
};
TwoAdaptedRuns HopTwiceAdapted(const std::shared_ptr<const plant::PlantModel>& model,
                               HopProfile profile) {
  const HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  const fuzzy::Rulebase rulebase =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  FuzzyHopSettings settings;
  settings.profile = std::move(profile);
  settings.adapt = true;
  FuzzyHopController first(params, *model, rulebase, fuzzy::Adaptation(rulebase.centres()),
                           settings);
  plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
  TwoAdaptedRuns runs;
  runs.first = RunController(robot, *model, first);
  FuzzyHopController second(params, *model, rulebase, first.adaptation(), settings);
  runs.second = RunController(robot, *model, second);
  runs.hops = second.hops();
  return runs;
}
TwoAdaptedRuns HopTable41Twice(const std::shared_ptr<const plant::PlantModel>& model) {
  return HopTwiceAdapted(model,
                         LoadHopProfile(plant::FindConfigFile("profiles/table-4-1.yaml"), {}));
}

TEST(FuzzyHopping, Table41HopsWithoutAFallAndFollowsTheVelocityStep) {
  const TwoAdaptedRuns runs = HopTable41Twice(NominalModel());
  ASSERT_EQ(runs.first.end, RunResult::End::kCompleted) << runs.first.message;
  ASSERT_EQ(runs.second.end, RunResult::End::kCompleted) << runs.second.message;
  const std::vector<HopRecord>& hops = runs.hops;
  ASSERT_EQ(hops.size(), 30u);
  // Table 4.1: 15 hops at 0.58 m / 0 m/s, then 15 at -0.2 m/s. Every hop stays inside the
  // rulebase's range (0.54-0.62 m), and the last five hops of each segment average within
  // 5 cm/s of its velocity (the thesis' transition bound).
  for (const HopRecord& h : hops) {
    EXPECT_GT(h.height_m, 0.54) << "hop " << h.index;
    EXPECT_LT(h.height_m, 0.62) << "hop " << h.index;
  }
  for (int end : {15, 30}) {
    double mean = 0;
    for (int i = end - 5; i < end; ++i) mean += hops[i].velocity_m_s / 5;
    const double desired = end == 15 ? 0.0 : -0.20;
    EXPECT_NEAR(mean, desired, 0.05) << "segment ending at hop " << end;
  }
}

/// The shipped hopping file's text without the line that holds key.
std::string WithoutLineOf(const std::string& yaml, const std::string& key) {
  const std::size_t at = yaml.find(key + ":");
  if (at == std::string::npos) {
    ADD_FAILURE() << key << " is not in the shipped hopping file";
    return yaml;
  }
  const std::size_t line_start = yaml.rfind('\n', at) + 1;
  std::string text = yaml;
  text.erase(line_start, yaml.find('\n', at) + 1 - line_start);
  return text;
}

/// The ConfigError the text gives, or "" if it loads.
std::string HoppingConfigError(const std::string& yaml) {
  try {
    (void)ParseHoppingParameters(yaml, "hopping.yaml");
  } catch (const plant::ConfigError& e) {
    return e.what();
  }
  return "";
}

// The shipped file turns the normalised adaptation on; the key is required like every other.
TEST(FuzzyHopping, TheAdaptationsNormalisationIsReadFromTheFileAndRequired) {
  const std::string yaml = fuzzy::ReadWholeFile(DefaultHoppingConfigPath());
  EXPECT_TRUE(ParseHoppingParameters(yaml, "hopping.yaml").adaptation.normalised);
  const std::string off =
      plant::EditYamlValues(yaml, "hopping.yaml", {{"adaptation.normalised", "false"}});
  EXPECT_FALSE(ParseHoppingParameters(off, "hopping.yaml").adaptation.normalised);
  EXPECT_TRUE(
      Has(HoppingConfigError(WithoutLineOf(yaml, "normalised")), "adaptation.normalised: missing"));
}

// The shipped file takes the hop velocity as the flight's least-squares slope and Table 3.2's
// as Sec. 3.1's displacement over the time; the key is required and must be true or false.
TEST(FuzzyHopping, TheHopVelocitysEstimatorIsReadFromTheFileAndRequired) {
  const std::string yaml = fuzzy::ReadWholeFile(DefaultHoppingConfigPath());
  EXPECT_TRUE(
      ParseHoppingParameters(yaml, "hopping.yaml").state_machine.hop_velocity_least_squares);
  EXPECT_FALSE(LoadHoppingParameters(plant::FindConfigFile(kTable32HoppingConfigFile))
                   .state_machine.hop_velocity_least_squares);
  const std::string key = "state_machine.hop_velocity_least_squares";
  EXPECT_TRUE(Has(HoppingConfigError(WithoutLineOf(yaml, "hop_velocity_least_squares")),
                  key + ": missing"));
  const std::string bad =
      HoppingConfigError(plant::EditYamlValues(yaml, "hopping.yaml", {{key, "2"}}));
  EXPECT_TRUE(Has(bad, key + ": expected true or false")) << bad;
}

// The shared fractions are required, and a value outside [0, 1] is an error naming the key
// and the range.
TEST(FuzzyHopping, TheAdaptationsSharedFractionsAreRequiredAndRangeChecked) {
  const std::string yaml = fuzzy::ReadWholeFile(DefaultHoppingConfigPath());
  const HoppingParameters shipped = ParseHoppingParameters(yaml, "hopping.yaml");
  EXPECT_EQ(shipped.adaptation.height_shared_fraction, 0.85);
  EXPECT_EQ(shipped.adaptation.velocity_shared_fraction, 0.5);
  for (const std::string key : {"height_shared_fraction", "velocity_shared_fraction"}) {
    SCOPED_TRACE(key);
    const std::string missing = HoppingConfigError(WithoutLineOf(yaml, key));
    EXPECT_TRUE(Has(missing, "adaptation." + key + ": missing")) << missing;
    const std::string outside = HoppingConfigError(
        plant::EditYamlValues(yaml, "hopping.yaml", {{"adaptation." + key, "1.5"}}));
    EXPECT_TRUE(Has(outside, "adaptation." + key)) << outside;
    EXPECT_TRUE(Has(outside, "[0, 1]")) << outside;
  }
}

// The plant of every perturbation that costs thrust at once (torso +15 %, springs -15 %,
// gears -10 %, friction -15 %) needs about 80 motor rad of common thrust where the nominal
// plant needs 59. Moved rule by rule (the shared fractions at 0), the adaptation learns more
// thrust on the rules the climbing hops use than on the others, and the second run's hops
// alternate between about 0.55 and 0.59 m (docs/CONTROL.md §4). With the shared parts that
// run keeps Sec. 4.4's height and transition bounds (1 cm, 5 cm/s).
TEST(FuzzyHopping, SharedAdaptationKeepsTheCombinedPlantsHeightsWithinSec44sBound) {
  KURMET_RELEASE_ONLY("FuzzyHopping.Table41HopsWithoutAFallAndFollowsTheVelocityStep");
  const TwoAdaptedRuns runs =
      HopTable41Twice(std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(
          plant::DefaultPlantConfigPath(),
          {"torso.mass_kg=13.915", "usea.spring_stiffness_nm_rad=25.5",
           "gearbox.forward_efficiency=0.648", "gearbox.backward_efficiency=0.495",
           "ground.static_friction=0.34", "ground.kinetic_friction=0.255"})));
  ASSERT_EQ(runs.first.end, RunResult::End::kCompleted) << runs.first.message;
  ASSERT_EQ(runs.second.end, RunResult::End::kCompleted) << runs.second.message;
  const HopRunSummary s = SummarizeHops(runs.hops);
  EXPECT_EQ(s.hops, 30);
  EXPECT_LE(s.steady_max_height_error_m, 0.01);
  EXPECT_LE(s.transition_max_velocity_error_m_s, 0.05);
}

// The keys of the thigh's PRE_LO (its latest after the shank, and after a deep thrust) are
// required like every other key, and a value outside its range is an error naming the key and
// the range.
TEST(FuzzyHopping, TheThighsPreLiftoffKeysAreRequiredAndRangeChecked) {
  const std::string yaml = fuzzy::ReadWholeFile(DefaultHoppingConfigPath());
  const StateMachineParameters shipped = ParseHoppingParameters(yaml, "hopping.yaml").state_machine;
  EXPECT_EQ(shipped.pre_liftoff_thigh_max_lag_s, 0.020);
  EXPECT_EQ(shipped.pre_liftoff_knee_straight_by_s, 0.045);
  EXPECT_EQ(shipped.pre_liftoff_assumed_motor_rate_rad_s, 11.0);
  struct Key {
    const char* name;
    std::vector<const char*> outside;
    const char* range;
  };
  for (const Key& k :
       {Key{"pre_liftoff_thigh_max_lag_s", {"-0.01", "2.5"}, "[0, 2]"},
        Key{"pre_liftoff_knee_straight_by_s", {"-0.01", "2.5"}, "[0, 2]"},
        Key{"pre_liftoff_assumed_motor_rate_rad_s", {"0.05", "2000"}, "[0.1, 1000]"}}) {
    const std::string key = std::string("state_machine.") + k.name;
    const std::string missing = HoppingConfigError(WithoutLineOf(yaml, k.name));
    EXPECT_TRUE(Has(missing, key + ": missing")) << missing;
    for (const char* value : k.outside) {
      const std::string outside =
          HoppingConfigError(plant::EditYamlValues(yaml, "hopping.yaml", {{key, value}}));
      EXPECT_TRUE(Has(outside, key)) << outside;
      EXPECT_TRUE(Has(outside, k.range)) << outside;
    }
  }
}

/// Lift-offs with a shank motor at or past the thigh motor (the knee aimed at its singularity),
/// hopping `hops` hops at this height and velocity from the held start without adaptation; every
/// rule's common thrust raised by `extra_comm_motor_rad`, as an adaptation that has climbed
/// would raise it.
int LateShankLiftoffs(const HoppingParameters& params, int hops, double height_m,
                      double velocity_m_s, double extra_comm_motor_rad = 0) {
  const auto model = NominalModel();
  const fuzzy::Rulebase rulebase =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  fuzzy::Adaptation raised(rulebase.centres());
  for (int flat = 0; flat < raised.size(); ++flat) raised.Set(flat, {extra_comm_motor_rad, 0}, 1);
  FuzzyHopSettings settings;
  settings.profile.segments = {{hops, height_m, velocity_m_s}};
  FuzzyHopController hop(params, *model, rulebase, raised, settings);
  plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
  const RunResult run = RunController(robot, *model, hop);
  EXPECT_EQ(run.end, RunResult::End::kCompleted) << run.message;
  EXPECT_EQ(hop.hops().size(), static_cast<std::size_t>(hops));
  int late = 0;
  for (const HopRecord& record : hop.hops()) late += record.shank_unsafe_at_liftoff ? 1 : 0;
  return late;
}

TEST(FuzzyHopping, FastForwardHopsLiftOffWithTheShankOnTheSafeSide) {
  KURMET_RELEASE_ONLY("control.StateMachineTest.AWideKneeGapSendsTheThighSoonerThanTheLag");
  const HoppingParameters shipped = LoadHoppingParameters(DefaultHoppingConfigPath());
  EXPECT_EQ(LateShankLiftoffs(shipped, 12, 0.58, 0.5), 0);
  EXPECT_EQ(LateShankLiftoffs(shipped, 20, 0.62, 0.5), 0);
  // The thesis' p-triggers alone leave the thigh thrusting until a few ms before lift-off at
  // 0.58 m, the knee motors past straight (Sec. 3.2.1 asks them back before lift-off).
  HoppingParameters p_triggers = shipped;
  p_triggers.state_machine.pre_liftoff_thigh_max_lag_s = kPreLiftoffThighMaxLagRange_s.max;
  p_triggers.state_machine.pre_liftoff_knee_straight_by_s = kPreLiftoffKneeStraightByRange_s.max;
  EXPECT_GE(LateShankLiftoffs(p_triggers, 12, 0.58, 0.5), 6);
  // A deep thrust, 28 motor rad more common thrust at every rule: the lag alone leaves the knee
  // motors too far past straight to close before lift-off (18 of 20 measured), the rule for a
  // deep thrust sends the thigh sooner (none; 25-32 rad give the same, 35 rad too much for it).
  HoppingParameters lag_alone = shipped;
  lag_alone.state_machine.pre_liftoff_knee_straight_by_s = kPreLiftoffKneeStraightByRange_s.max;
  EXPECT_EQ(LateShankLiftoffs(shipped, 20, 0.58, 0.5, 28.0), 0);
  EXPECT_GE(LateShankLiftoffs(lag_alone, 20, 0.58, 0.5, 28.0), 10);
}

// The range's fast high corner, hopped as the range figure hops each cell: 30 hops at 0.62 m,
// +0.5 m/s, the reference ramped from the held start, twice with adaptation on, the second run
// from the first's. Its last 20 hops keep Sec. 4.4's steady bounds (1 cm, 2.5 cm/s) with every
// lift-off safe: the gentle height factor in theta_vl keeps a high hop from placing the next
// touchdown so much steeper that the hops alternate at nearly the same thrust (docs/CONTROL.md
// §4, "The touchdown angle's height factor").
TEST(FuzzyHopping, TheRangesFastHighCornerKeepsSec44sSteadyBoundsOnTheSecondRun) {
  KURMET_RELEASE_ONLY("FuzzyHopping.Table41HopsWithoutAFallAndFollowsTheVelocityStep");
  HopProfile corner;
  corner.segments = {{30, 0.62, 0.5}};
  const TwoAdaptedRuns runs = HopTwiceAdapted(NominalModel(), corner);
  ASSERT_EQ(runs.first.end, RunResult::End::kCompleted) << runs.first.message;
  ASSERT_EQ(runs.second.end, RunResult::End::kCompleted) << runs.second.message;
  ASSERT_EQ(runs.hops.size(), 30u);
  for (std::size_t k = 10; k < 30; ++k) {
    const HopRecord& h = runs.hops[k];
    EXPECT_LE(std::abs(h.height_error_m), 0.01) << "hop " << h.index;
    EXPECT_LE(std::abs(h.velocity_error_m_s), 0.025) << "hop " << h.index;
    EXPECT_FALSE(h.shank_unsafe_at_liftoff) << "hop " << h.index;
  }
}

// Found by fuzzing (fuzz/corpus/fuzz_hop_profile/map-key.yaml): a key that is a mapping was
// a yaml-cpp exception, not the documented ConfigError.
TEST(HopProfile, AKeyThatIsNotANameIsAConfigError) {
  try {
    ParseHopProfile("segments:\n- {}:\n", "p.yaml", ProfileRange{});
    FAIL() << "accepted a bad profile";
  } catch (const plant::ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("p.yaml: segments[0].(a key that is not a name): unknown key"),
        std::string::npos)
        << e.what();
  }
}

TEST(HopProfile, ErrorsNameTheSegmentTheFieldAndTheRange) {
  const ProfileRange range;
  try {
    ParseHopProfile(
        "segments:\n  - {hops: 5, height_m: 0.58, velocity_m_s: 0}\n"
        "  - {hops: 0, height_m: .nan, velocity_m_s: 0.9}\n  - {hops: 2, height_m: 0.58, "
        "velocity_m_s: 0, speed: 1}\n",
        "p.yaml", range);
    FAIL() << "accepted a bad profile";
  } catch (const plant::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("p.yaml: segments[1].hops: 0 is outside the allowed range [1, 10000]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("segments[1].height_m: nan is outside the allowed range [0.54, 0.62]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("segments[1].velocity_m_s: 0.9 is outside the allowed range [-0.6, 0.6]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("segments[2].speed: unknown key"), std::string::npos) << what;
  }
  const HopProfile table43 =
      LoadHopProfile(plant::FindConfigFile("profiles/table-4-3.yaml"), range);
  EXPECT_EQ(table43.total_hops(), 55);  // Table 4.3: hops 1-55
  EXPECT_DOUBLE_EQ(table43.SegmentOfHop(16).velocity_m_s, -0.40);
  EXPECT_DOUBLE_EQ(table43.SegmentOfHop(46).height_m, 0.60);
}

TEST(RulebaseTraining, ThePlanSeedsEveryRuleFromAnAdjacentOne) {
  const fuzzy::Rulebase rulebase{fuzzy::MembershipCentres{}};
  const TrainingPlan plan = MakeTrainingPlan(rulebase);
  ASSERT_EQ(plan.order.size(), 189u);
  EXPECT_EQ(fuzzy::ToString(rulebase.Index(plan.order.front())), "2422");
  for (int rule : plan.order) {
    if (plan.parent[rule] < 0) continue;
    const auto a = rulebase.Index(rule).digit, b = rulebase.Index(plan.parent[rule]).digit;
    int differing = 0, distance = 0;
    for (int i = 0; i < 4; ++i) {
      differing += a[i] != b[i];
      distance += std::abs(a[i] - b[i]);
    }
    EXPECT_EQ(differing, 1);
    EXPECT_EQ(distance, 1);
  }
}

TEST(RulebaseTraining, TheResultIsTheSameForAnyThreadCount) {
  KURMET_RELEASE_ONLY("AHoppingStartPassGivesTheSameResultForAnyThreadCount");
  const auto model = NominalModel();
  HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  // A small grid (16 rules) keeps this fast; the plan and the threads are the same code.
  params.centres = {{{0.56, 0.60}, {0.0, 0.2}, {-0.01, 0.01}, {-0.05, 0.05}}};
  params.training.max_iterations = 10;
  params.training.hopping_start_pass = false;  // the first pass alone (the next test: both)
  TrainingSummary one, two;
  const fuzzy::Rulebase a = TrainRulebase(model, plant::NamedIntegrator("default"), params,
                                          TrainingOptions::OnThreads(1), &one);
  const fuzzy::Rulebase b = TrainRulebase(model, plant::NamedIntegrator("default"), params,
                                          TrainingOptions::OnThreads(2), &two);
  EXPECT_EQ(one.rules, 16);
  EXPECT_EQ(fuzzy::RulebaseToJson(a), fuzzy::RulebaseToJson(b));
  EXPECT_EQ(one.test_hops, two.test_hops);
}

TEST(RulebaseTraining, AHoppingStartPassGivesTheSameResultForAnyThreadCount) {
  const auto model = NominalModel();
  HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  params.centres = {{{0.56, 0.60}, {0.0, 0.2}, {-0.01, 0.01}, {-0.05, 0.05}}};
  // Two test hops a rule and pass keep this fast under the sanitizers too.
  params.training.max_iterations = 2;
  params.training.hopping_start_pass = true;
  params.training.hopping_start_max_iterations = 2;
  TrainingSummary one, two;
  std::vector<TrainingProgress> progress;
  TrainingOptions reporting = TrainingOptions::OnThreads(1);
  reporting.on_progress = [&](const TrainingProgress& p) { progress.push_back(p); };
  const fuzzy::Rulebase a =
      TrainRulebase(model, plant::NamedIntegrator("default"), params, reporting, &one);
  const fuzzy::Rulebase b = TrainRulebase(model, plant::NamedIntegrator("default"), params,
                                          TrainingOptions::OnThreads(2), &two);
  EXPECT_EQ(fuzzy::RulebaseToJson(a), fuzzy::RulebaseToJson(b));
  EXPECT_EQ(one.test_hops, two.test_hops);
  // Each of the 16 rules once in each pass, reported as such.
  ASSERT_EQ(progress.size(), 32u);
  EXPECT_EQ(progress[15].pass, 1);
  EXPECT_EQ(progress[15].rules_done, 16);
  EXPECT_EQ(progress[16].pass, 2);
  EXPECT_EQ(progress[16].rules_done, 1);
  EXPECT_EQ(progress.back().passes, 2);
  EXPECT_EQ(progress.back().rules_done, progress.back().rules_total);
  EXPECT_EQ(progress.back().eta_s, 0.0);
}

HopThrust ShippedThrust(double height_m, double velocity_m_s) {
  const fuzzy::Rulebase rulebase =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  const fuzzy::ThrustAngles t =
      fuzzy::ToThrustAngles(fuzzy::Infer(rulebase, {height_m, velocity_m_s, 0, 0}).outputs);
  return {t.thigh_motor_rad, t.shank_motor_rad};
}

TEST(TestHop, AWarmUpHopUsesItsOwnThrustAndTheTestHopFollowsItsTof) {
  const auto model = NominalModel();
  const HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  const auto integrator = plant::NamedIntegrator("default");
  const HopThrust warm = ShippedThrust(0.58, 0.2);
  const HopThrust test{warm.thigh_motor_rad + 5, warm.shank_motor_rad - 3};
  const TestHopResult alone = RunTestHop(model, integrator, params, {0.58, 0.2, {}}, warm);
  const TestHopResult after = RunTestHop(model, integrator, params, {0.58, 0.2, warm}, test);
  ASSERT_TRUE(alone.outcome) << alone.failure;
  ASSERT_TRUE(after.outcome) << after.failure;
  ASSERT_TRUE(after.warm_up);
  EXPECT_FALSE(alone.warm_up);
  // The warm-up hop is the static test hop at its thrust, to the last bit.
  EXPECT_EQ(after.warm_up->height_m, alone.outcome->height_m);
  EXPECT_EQ(after.warm_up->velocity_m_s, alone.outcome->velocity_m_s);
  EXPECT_EQ(after.warm_up->thrust.thigh_motor_rad, warm.thigh_motor_rad);
  // The test hop is the second, with the test thrust, its stance after the warm-up's TOF.
  EXPECT_EQ(after.outcome->index, 2);
  EXPECT_EQ(after.outcome->thrust.thigh_motor_rad, test.thigh_motor_rad);
  EXPECT_EQ(after.outcome->thrust.shank_motor_rad, test.shank_motor_rad);
  EXPECT_GT(after.outcome->touchdown_t_s, after.warm_up->tof_t_s);
}

void ExpectSameHop(const HopOutcome& a, const HopOutcome& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.tof_t_s, b.tof_t_s);
  EXPECT_EQ(a.height_m, b.height_m);
  EXPECT_EQ(a.velocity_m_s, b.velocity_m_s);
  EXPECT_EQ(a.touchdown_t_s, b.touchdown_t_s);
  EXPECT_EQ(a.liftoff_t_s, b.liftoff_t_s);
  EXPECT_EQ(a.thrust.thigh_motor_rad, b.thrust.thigh_motor_rad);
  EXPECT_EQ(a.thrust.shank_motor_rad, b.thrust.shank_motor_rad);
  EXPECT_EQ(a.virtual_leg_rad, b.virtual_leg_rad);
  EXPECT_EQ(a.bottom_height_m, b.bottom_height_m);
  EXPECT_EQ(a.peak_current_a, b.peak_current_a);
  EXPECT_EQ(a.current_saturated, b.current_saturated);
  EXPECT_EQ(a.current_folded_back, b.current_folded_back);
  EXPECT_EQ(a.supply_limited, b.supply_limited);
  EXPECT_EQ(a.joint_limit_contact, b.joint_limit_contact);
  EXPECT_EQ(a.shank_unsafe_at_liftoff, b.shank_unsafe_at_liftoff);
}

// The training makes the run up to a rule's test hop's touchdown once (with the warm-up hop
// in the hopping-start pass) and starts each test hop from a copy of that run: each must be
// the hop an uninterrupted run from the start makes, to the last bit, whatever test hops
// were made before it.
TEST(TestHop, TestHopsFromOneStartAreTheUninterruptedRunsToTheLastBit) {
  const auto model = NominalModel();
  const HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  const auto integrator = plant::NamedIntegrator("default");
  const HopThrust warm = ShippedThrust(0.58, 0.2);
  for (const TestHopStart& start : {TestHopStart{0.58, 0.2, {}}, TestHopStart{0.58, 0.2, warm}}) {
    const TestHopsFromOneStart test_hops(model, integrator, params, start);
    ASSERT_TRUE(test_hops.shares_start()) << "the test hops should continue the shared run";
    for (const HopThrust& test : {HopThrust{warm.thigh_motor_rad + 5, warm.shank_motor_rad - 3},
                                  HopThrust{warm.thigh_motor_rad - 4, warm.shank_motor_rad + 2},
                                  HopThrust{warm.thigh_motor_rad + 5, warm.shank_motor_rad - 3}}) {
      plant::SimulatedRobot robot(model, integrator);
      TestHopController uninterrupted(params, *model, start, test);
      RunSettings settings;
      settings.hold_s = 0.001;
      const RunResult run = RunController(robot, *model, uninterrupted, {}, settings);
      ASSERT_EQ(run.end, RunResult::End::kCompleted) << run.message;
      ASSERT_TRUE(uninterrupted.outcome());
      const TestHopResult copied = test_hops.Run(test);
      ASSERT_TRUE(copied.outcome) << copied.failure;
      ASSERT_EQ(copied.warm_up.has_value(), start.warm_up.has_value());
      if (start.warm_up) ExpectSameHop(*copied.warm_up, *uninterrupted.warm_up());
      ExpectSameHop(*copied.outcome, *uninterrupted.outcome());
      EXPECT_EQ(copied.outcome->thrust.thigh_motor_rad, test.thigh_motor_rad);
      EXPECT_EQ(copied.outcome->thrust.shank_motor_rad, test.shank_motor_rad);
    }
  }
}

// With a zero hold time the thrust is used at the touchdown itself, and an adaptive
// integrator keeps its step size from one tick to the next: there is no exact copy to start
// from, and each test hop is a whole run.
TEST(TestHop, WithAZeroHoldTimeOrAnAdaptiveIntegratorEachTestHopIsAWholeRun) {
  const auto model = NominalModel();
  const HoppingParameters shipped = LoadHoppingParameters(DefaultHoppingConfigPath());
  HoppingParameters no_hold = shipped;
  no_hold.state_machine.hold_time_s = {0.0, 0.0};
  const HopThrust base = ShippedThrust(0.58, 0.0);
  const TestHopStart start{0.58, 0.0, {}};
  for (const auto& [params, integrator_name] :
       {std::pair{no_hold, "default"}, std::pair{shipped, "erk-bs3-adaptive"}}) {
    const auto integrator = plant::NamedIntegrator(integrator_name);
    const TestHopsFromOneStart test_hops(model, integrator, params, start);
    EXPECT_FALSE(test_hops.shares_start()) << integrator_name;
    for (const HopThrust& test :
         {base, HopThrust{base.thigh_motor_rad + 5, base.shank_motor_rad}}) {
      const TestHopResult whole = RunTestHop(model, integrator, params, start, test);
      const TestHopResult run = test_hops.Run(test);
      ASSERT_EQ(whole.outcome.has_value(), run.outcome.has_value()) << whole.failure;
      if (whole.outcome) ExpectSameHop(*run.outcome, *whole.outcome);
    }
  }
}

TEST(RulebaseTraining, ARuleTrainedAfterAWarmUpHopAimsFromTheWarmUpTof) {
  const auto model = NominalModel();
  const HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  const auto integrator = plant::NamedIntegrator("default");
  const double dh_tol = params.training.height_tolerance_m;
  const double dv_tol = params.training.velocity_tolerance_m_s;
  // A warm-up 10 motor rad of comm stronger than holding 0.58 m needs: its TOF is above the
  // premise's height by more than the tolerance, so a target taken from the premise instead
  // of that TOF would show.
  HopThrust warm = ShippedThrust(0.58, 0.2);
  warm.thigh_motor_rad += 10;
  warm.shank_motor_rad += 10;
  const fuzzy::FuzzyInputs premise{0.58, 0.2, 0.02, 0};
  const fuzzy::Rulebase rulebase =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  fuzzy::FuzzyOutputs outputs;
  OutputSensitivity sensitivity = ThesisSensitivity(params.training);
  const fuzzy::RuleTraining record =
      TrainRule(model, integrator, params, premise, fuzzy::Infer(rulebase, premise).outputs,
                &outputs, &sensitivity, warm);
  ASSERT_TRUE(record.converged);
  // Checked apart from the training: the trained thrust, hopped after the same warm-up, ends
  // dh_d = 2 cm above the warm-up's TOF and at its velocity (dv_d = 0), within Table 3.4's
  // tolerances; and that TOF is not the premise's.
  const fuzzy::ThrustAngles t = fuzzy::ToThrustAngles(outputs);
  const TestHopResult hop = RunTestHop(model, integrator, params, {0.58, 0.2, warm},
                                       {t.thigh_motor_rad, t.shank_motor_rad});
  ASSERT_TRUE(hop.outcome && hop.warm_up) << hop.failure;
  EXPECT_GT(hop.warm_up->height_m - premise.height_m, 2 * dh_tol);
  EXPECT_NEAR(hop.outcome->height_m, hop.warm_up->height_m + 0.02, dh_tol);
  EXPECT_NEAR(hop.outcome->velocity_m_s, hop.warm_up->velocity_m_s, dv_tol);
}

}  // namespace
}  // namespace kurmet::control
