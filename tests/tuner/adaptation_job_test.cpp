// On-line adaptation as a job: its runs are the hop kind's successive adapted runs (the same
// adaptation, to the bit), the second keeps Sec. 4.4's bounds on Table 4.1 as the thesis
// measured it; stopped after a run and resumed, the job runs only the runs not recorded and
// ends with the same adaptation; bad adapt specs name their field and the allowed range.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/simulated_robot.hpp"
#include "tests/release_only.hpp"
#include "tests/tuner/wait_done.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::tuner {
namespace {

using namespace std::chrono_literals;
using testing::WaitDone;

JobSpec AdaptSpec(int runs) {
  JobSpec spec;
  spec.kind = "adapt";
  spec.optimiser.algorithm.clear();
  spec.adapt.profile_yaml =
      control::fuzzy::ReadWholeFile(plant::FindConfigFile("profiles/table-4-1.yaml"));
  spec.adapt.runs = runs;
  return spec;
}

TEST(AdaptationJob, ItsRunsAreTheHopKindsSuccessiveAdaptedRuns) {
  JobStore store({});
  JobManager jobs(store, {});
  const JobSnapshot submitted = jobs.Submit(AdaptSpec(2), "");
  EXPECT_EQ(submitted.spec.optimiser.max_evaluations, 2);
  const JobSnapshot done = WaitDone(jobs, submitted.job.number);
  ASSERT_EQ(done.job.state, JobState::kSucceeded) << done.job.error;
  const auto r = nlohmann::json::parse(done.job.result_json);

  // Twice Table 4.1 with the shipped rulebase, the second from the first's adaptation.
  const auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  const control::HoppingParameters params =
      control::LoadHoppingParameters(control::DefaultHoppingConfigPath());
  const control::fuzzy::Rulebase rulebase =
      control::fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  control::FuzzyHopSettings settings;
  settings.profile = control::LoadHopProfile(plant::FindConfigFile("profiles/table-4-1.yaml"), {});
  settings.adapt = true;
  control::fuzzy::Adaptation adaptation(rulebase.centres());
  control::HopRunSummary second;
  for (int run = 1; run <= 2; ++run) {
    control::FuzzyHopController hop(params, *model, rulebase, adaptation, settings);
    plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
    ASSERT_EQ(control::RunController(robot, *model, hop).end, control::RunResult::End::kCompleted);
    adaptation = hop.adaptation();
    second = control::SummarizeHops(hop.hops());
  }
  EXPECT_EQ(r.at("adaptation_json").get<std::string>(),
            control::fuzzy::AdaptationToJson(adaptation));
  EXPECT_EQ(r.at("adapted_rules").get<int>(), adaptation.adapted_rules());
  const auto records = store.Evaluations(done.job.number);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(MetricValue(records[1].evaluation, "steady_max_velocity_error_m_s"),
            second.steady_max_velocity_error_m_s);
  // Sec. 4.4 on the job's second adapted run (the one Table 4.2 reports): 1 cm, 2.5 cm/s,
  // 5 cm/s.
  const Evaluation& run2 = records[1].evaluation;
  EXPECT_EQ(MetricValue(run2, "completed"), 1.0);
  EXPECT_LE(MetricValue(run2, "steady_max_height_error_m"), 0.01);
  EXPECT_LE(MetricValue(run2, "steady_max_velocity_error_m_s"), 0.025);
  EXPECT_LE(MetricValue(run2, "transition_max_velocity_error_m_s"), 0.05);
}

TEST(AdaptationJob, AStoppedAndResumedJobRunsOnlyTheRunsNotRecorded) {
  KURMET_RELEASE_ONLY("JobManager's and TrainingJob's resume tests");
  std::string whole;
  {
    JobStore store({});
    JobManager jobs(store, {});
    const JobSnapshot done = WaitDone(jobs, jobs.Submit(AdaptSpec(3), "").job.number);
    ASSERT_EQ(done.job.state, JobState::kSucceeded) << done.job.error;
    whole = nlohmann::json::parse(done.job.result_json).at("adaptation_json").get<std::string>();
  }
  const auto dir = testing::MakeTemporaryDirectory("adaptation-job");
  const auto path = dir / "tuner.sqlite";
  const testing::StoppedJob stopped = testing::SubmitAndStopAfter(path, AdaptSpec(3), 1);
  const long number = stopped.number;
  const int recorded_at_stop = stopped.recorded;
  if (recorded_at_stop == 3) GTEST_SKIP() << "the job ended before the stop reached it";
  JobStore store(path);
  JobManager jobs(store, {});
  const JobSnapshot resumed = WaitDone(jobs, number);
  ASSERT_EQ(resumed.job.state, JobState::kSucceeded) << resumed.job.error;
  EXPECT_EQ(resumed.evaluations_replayed, recorded_at_stop);
  EXPECT_EQ(store.EvaluationCount(number), 3);
  EXPECT_EQ(nlohmann::json::parse(resumed.job.result_json).at("adaptation_json").get<std::string>(),
            whole);
  std::filesystem::remove_all(dir);
}

TEST(AdaptationJob, BadAdaptSpecsNameTheirFieldAndTheAllowedRange) {
  JobStore store({});
  JobManager jobs(store, {});
  const auto refused = [&](const JobSpec& spec) {
    try {
      jobs.Submit(spec, "");
    } catch (const InvalidJob& e) {
      return e.field() + ": " + e.what();
    }
    return std::string("accepted");
  };
  JobSpec s = AdaptSpec(2);
  s.adapt.profile_yaml.clear();
  EXPECT_EQ(refused(s).rfind("profile_yaml: ", 0), 0u) << refused(s);
  s = AdaptSpec(0);
  EXPECT_EQ(refused(s), "runs: runs: 0 is not within [1, 100]");
  s = AdaptSpec(101);
  EXPECT_EQ(refused(s), "runs: runs: 101 is not within [1, 100]");
  s = AdaptSpec(2);
  s.adapt.start_height_m = std::nan("");
  EXPECT_NE(refused(s).find("start_height_m: start_height_m: nan is outside"), std::string::npos)
      << refused(s);
  s = AdaptSpec(2);
  s.adapt.start_height_m = 0.7;
  EXPECT_NE(refused(s).find("start_height_m: start_height_m: 0.7 is outside the allowed range "
                            "[0.54, 0.62] m"),
            std::string::npos)
      << refused(s);
  s = AdaptSpec(2);
  s.adapt.profile_yaml = "segments:\n  - {hops: 3, height_m: 0.70, velocity_m_s: 0}\n";
  EXPECT_NE(refused(s).find("profile_yaml: "), std::string::npos);
  EXPECT_NE(refused(s).find("[0.54, 0.62]"), std::string::npos) << refused(s);
  s = AdaptSpec(2);
  s.adapt.adaptation_json = "{}";
  EXPECT_EQ(refused(s).rfind("adaptation_json: ", 0), 0u) << refused(s);
  s = AdaptSpec(2);
  s.optimiser.algorithm = "cobyla";
  EXPECT_EQ(refused(s).rfind("algorithm: ", 0), 0u) << refused(s);
}

}  // namespace
}  // namespace kurmet::tuner
