// Rulebase training as a job: on a 16-rule grid with short training, the job's rulebase is
// the one the training itself makes (each rule one recorded evaluation, the file in the
// result), its max_evaluations its rules times its passes, bad train specs name their
// field; stopped in the middle and resumed on the same store, it trains only the rules not
// recorded and ends with the same rulebase, to the bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/rulebase_training.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_yaml_edit.hpp"
#include "tests/release_only.hpp"
#include "tests/tuner/wait_done.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::tuner {
namespace {

using namespace std::chrono_literals;
using testing::WaitDone;

// The shipped hopping file on a 2 x 2 x 2 x 2 grid around 0.58 m, at most 4 test hops a rule
// in either pass: 16 rules, 32 evaluations, about a second (half a minute under ASan).
const std::string& SmallHoppingYaml() {
  static const std::string text = plant::EditYamlValues(
      control::fuzzy::ReadWholeFile(control::DefaultHoppingConfigPath()), "hopping",
      {{"fuzzy.centres.h_o", "[0.56, 0.60]"},
       {"fuzzy.centres.v_o", "[-0.1, 0.1]"},
       {"fuzzy.centres.dh_d", "[-0.01, 0.01]"},
       {"fuzzy.centres.dv_d", "[-0.1, 0.1]"},
       {"training.max_iterations", "4"},
       {"training.hopping_start_max_iterations", "4"}});
  return text;
}

JobSpec TrainSpec() {
  JobSpec spec;
  spec.kind = "train";
  spec.optimiser.algorithm.clear();
  spec.optimiser.workers = 2;
  spec.params_yaml = SmallHoppingYaml();
  return spec;
}

TEST(TrainingJob, TheJobsRulebaseIsTheTrainingsEachRuleARecordedEvaluation) {
  KURMET_RELEASE_ONLY("TrainingJob.ACancelAsTheLastRuleEndsKeepsTheWholeRulebase");
  JobStore store({});
  JobManager jobs(store, {});
  const JobSnapshot submitted = jobs.Submit(TrainSpec(), "");
  EXPECT_EQ(submitted.spec.optimiser.max_evaluations, 32);  // 16 rules, 2 passes
  const JobSnapshot done = WaitDone(jobs, submitted.job.number);
  ASSERT_EQ(done.job.state, JobState::kSucceeded) << done.job.error;
  const auto r = nlohmann::json::parse(done.job.result_json);
  EXPECT_EQ(r.at("evaluations").get<int>(), 32);
  EXPECT_EQ(r.at("stop_reason").get<std::string>(), "completed");
  EXPECT_EQ(store.EvaluationCount(done.job.number), 32);
  const control::fuzzy::Rulebase job =
      control::fuzzy::ParseRulebaseJson(r.at("rulebase_json").get<std::string>(), "rulebase_json");
  ASSERT_EQ(job.size(), 16);

  const control::HoppingParameters p = control::ParseHoppingParameters(SmallHoppingYaml(), "");
  const auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  control::TrainingSummary summary;
  const control::fuzzy::Rulebase direct =
      control::TrainRulebase(model, plant::NamedIntegrator("default"), p,
                             control::TrainingOptions::OnThreads(2), &summary);
  int unconverged = 0;
  for (int flat = 0; flat < 16; ++flat) {
    EXPECT_EQ(job.rule(flat).outputs, direct.rule(flat).outputs) << flat;
    unconverged += direct.rule(flat).training->converged ? 0 : 1;
  }
  EXPECT_EQ(r.at("rules_converged").get<int>(), 16 - unconverged);
  EXPECT_EQ(static_cast<int>(r.at("unconverged_rules").size()), unconverged);
  EXPECT_EQ(r.at("test_hops").get<int>(), summary.test_hops);
}

TEST(TrainingJob, BadTrainSpecsNameTheirField) {
  const auto field_of = [](const JobSpec& spec) {
    try {
      CheckJobSpec(spec);
    } catch (const InvalidJob& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  JobSpec s = TrainSpec();
  EXPECT_EQ(field_of(s), "accepted");
  s.optimiser.algorithm = "cobyla";
  EXPECT_EQ(field_of(s), "algorithm");
  s = TrainSpec();
  s.backend = "mpi";
  EXPECT_EQ(field_of(s), "backend");
  s = TrainSpec();
  s.optimiser.workers = -1;
  EXPECT_EQ(field_of(s), "workers");
  // Its budget is its rules: a NaN would not even store.
  s = TrainSpec();
  s.optimiser.max_seconds = std::nan("");
  EXPECT_EQ(field_of(s), "max_seconds");
  s = TrainSpec();
  s.optimiser.target_objective = 1.0;
  EXPECT_EQ(field_of(s), "target_objective");
  s = TrainSpec();
  s.params_yaml = "fuzzy:\n  centres:\n    h_o: [0.6, 0.5]\n";
  JobStore store({});
  JobManager jobs(store, {});
  try {
    jobs.Submit(s, "");
    FAIL() << "accepted";
  } catch (const InvalidJob& e) {
    EXPECT_EQ(e.field(), "params_yaml");
  }
}

TEST(TrainingJob, AStoppedAndResumedJobTrainsOnlyTheRulesNotRecorded) {
  KURMET_RELEASE_ONLY("JobManager's resume test");
  std::string whole;
  {
    JobStore store({});
    JobManager jobs(store, {});
    const JobSnapshot done = WaitDone(jobs, jobs.Submit(TrainSpec(), "").job.number);
    ASSERT_EQ(done.job.state, JobState::kSucceeded) << done.job.error;
    whole = nlohmann::json::parse(done.job.result_json).at("rulebase_json").get<std::string>();
  }
  const auto dir = testing::MakeTemporaryDirectory("training-job");
  const auto path = dir / "tuner.sqlite";
  // Just into the second pass (the first has 16 rules).
  const testing::StoppedJob stopped = testing::SubmitAndStopAfter(path, TrainSpec(), 17);
  ASSERT_TRUE(stopped.running);
  const long number = stopped.number;
  const int recorded_at_stop = stopped.recorded;
  ASSERT_GE(recorded_at_stop, 17);
  ASSERT_LT(recorded_at_stop, 32);
  JobStore store(path);
  JobManager jobs(store, {});
  const JobSnapshot resumed = WaitDone(jobs, number);
  ASSERT_EQ(resumed.job.state, JobState::kSucceeded) << resumed.job.error;
  EXPECT_EQ(resumed.evaluations_replayed, recorded_at_stop);
  std::set<std::pair<double, double>> rules;  // (pass, rule): each once
  for (const EvaluationRecord& r : store.Evaluations(number)) rules.insert({r.x[0], r.x[1]});
  EXPECT_EQ(rules.size(), 32u);
  EXPECT_EQ(store.EvaluationCount(number), 32);
  const auto r = nlohmann::json::parse(resumed.job.result_json);
  EXPECT_EQ(r.at("rulebase_json").get<std::string>(), whole);
  std::filesystem::remove_all(dir);
}

TEST(TrainingJob, ACancelledJobEndsCancelledWithItsRulesRecorded) {
  JobStore store({});
  JobManager jobs(store, {});
  const long number = jobs.Submit(TrainSpec(), "").job.number;
  auto s = jobs.Get(number);
  while (s->evaluations_done < 4) {
    s = jobs.WaitForChange(number, s->version, std::chrono::steady_clock::now() + 1s);
  }
  jobs.Cancel(number);
  const JobSnapshot done = WaitDone(jobs, number);
  EXPECT_EQ(done.job.state, JobState::kCancelled) << done.job.error;
  const int recorded = store.EvaluationCount(number);
  EXPECT_GE(recorded, 4);
  EXPECT_LT(recorded, 32);
}

TEST(TrainingJob, AFailingRecordStopsTheTrainingWithItsErrorNotTheProcess) {
  // The job's store throws from on_trained (a full disk): the training rethrows it once its
  // threads have stopped, so the job fails instead of the server terminating.
  const control::HoppingParameters p = control::ParseHoppingParameters(SmallHoppingYaml(), "");
  const auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  control::TrainingOptions options = control::TrainingOptions::OnThreads(2);
  int trained = 0;
  options.on_trained = [&](int, int, const control::TrainedRule&) {
    if (++trained == 3) throw std::runtime_error("disk full");
  };
  EXPECT_THROW(
      control::TrainRulebase(model, plant::NamedIntegrator("default"), p, options, nullptr),
      std::runtime_error);
  EXPECT_LT(trained, 8);  // stopped soon after, not trained to the end
}

TEST(TrainingJob, ACancelAsTheLastRuleEndsKeepsTheWholeRulebase) {
  // Cancelled once every rule of the last pass is trained: the training is complete.
  control::HoppingParameters p = control::ParseHoppingParameters(SmallHoppingYaml(), "");
  p.training.hopping_start_pass = false;
  const auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  control::TrainingOptions options = control::TrainingOptions::OnThreads(1);
  int trained = 0;
  options.on_trained = [&](int, int, const control::TrainedRule&) { ++trained; };
  options.cancelled = [&] { return trained == 16; };
  control::TrainingSummary summary;
  control::TrainRulebase(model, plant::NamedIntegrator("default"), p, options, &summary);
  EXPECT_EQ(trained, 16);
  EXPECT_FALSE(summary.cancelled);
}

}  // namespace
}  // namespace kurmet::tuner
