// The job manager on jump tuning: a job runs to its budget on a job thread and its result
// names the baseline; a manager stopped in the middle of a job and started again on the
// same store resumes it from the record and ends exactly as the same job run without a
// stop, with every evaluation recorded once; the queue refuses beyond its size; a queued
// job cancels at once, a running one after its evaluation; bad specs name their field.
#include "tuner/job_manager.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "tests/tuner/wait_done.hpp"

namespace kurmet::tuner {
namespace {

using namespace std::chrono_literals;

JobSpec Spec(int evaluations, const std::string& algorithm = "cobyla") {
  JobSpec spec;
  spec.kind = "jump";
  spec.optimiser.algorithm = algorithm;
  spec.optimiser.max_evaluations = evaluations;
  spec.optimiser.seed = 5;
  return spec;
}

using testing::WaitDone;

std::filesystem::path TempStore(const std::string& stem) {
  return kurmet::testing::MakeTemporaryDirectory("job-manager-" + stem) / "tuner.sqlite";
}

TEST(JobManager, AJobRunsToItsBudgetAndItsResultNamesTheBaseline) {
  JobStore store({});
  JobManager jobs(store, {});
  const JobSnapshot submitted = jobs.Submit(Spec(12), "");
  EXPECT_EQ(submitted.name, "operations/tune-" + std::to_string(submitted.job.number));
  const JobSnapshot done = WaitDone(jobs, submitted.job.number);
  ASSERT_EQ(done.job.state, JobState::kSucceeded) << done.job.error;
  EXPECT_EQ(done.evaluations_done, 12);
  EXPECT_EQ(store.EvaluationCount(done.job.number), 12);
  const auto r = nlohmann::json::parse(done.job.result_json);
  EXPECT_EQ(r.at("evaluations"), 12);
  EXPECT_EQ(r.at("stop_reason"), "max evaluations");
  // COBYLA's first evaluation is its start, Table 5.1: the baseline is that evaluation
  // (0.835 m, CONTROL.md §5), and the best is at least as high.
  EXPECT_NEAR(r.at("baseline_primary_height_m").get<double>(), 0.835, 0.005);
  EXPECT_EQ(r.at("best_params").size(), 16u);
  EXPECT_EQ(r.at("best_params")[6][0], "primary.thrust_comm_motor_rad");
  EXPECT_FALSE(r.at("baseline_constraints_ok").get<bool>());  // the knee in its stop
}

TEST(JobManager, AJobStoppedAndResumedEndsAsTheUninterruptedJobWithEachEvaluationRunOnce) {
  constexpr int kBudget = 30;
  JobSnapshot whole;
  {
    JobStore store({});
    JobManager jobs(store, {});
    whole = WaitDone(jobs, jobs.Submit(Spec(kBudget, "isres"), "").job.number);
    ASSERT_EQ(whole.job.state, JobState::kSucceeded) << whole.job.error;
  }
  const auto path = TempStore("resume");
  long number = 0;
  int recorded_at_stop = 0;
  {
    JobStore store(path);
    JobManager jobs(store, {});
    number = jobs.Submit(Spec(kBudget, "isres"), "").job.number;
    auto s = jobs.Get(number);
    while (s->evaluations_done < 10) {
      s = jobs.WaitForChange(number, s->version, std::chrono::steady_clock::now() + 1s);
    }
    jobs.Shutdown();  // in the middle: the job stays running in the store
    recorded_at_stop = store.EvaluationCount(number);
    ASSERT_EQ(store.Get(number)->state, JobState::kRunning);
  }
  ASSERT_GE(recorded_at_stop, 10);
  ASSERT_LT(recorded_at_stop, kBudget);
  JobStore store(path);
  JobManager jobs(store, {});
  const JobSnapshot resumed = WaitDone(jobs, number);
  ASSERT_EQ(resumed.job.state, JobState::kSucceeded) << resumed.job.error;
  EXPECT_EQ(resumed.job.resumes, 1);
  EXPECT_EQ(resumed.evaluations_replayed, recorded_at_stop);
  // Identical to the bit: the same best parameters, objective and evaluation count.
  const auto a = nlohmann::json::parse(whole.job.result_json);
  const auto b = nlohmann::json::parse(resumed.job.result_json);
  EXPECT_EQ(a.at("best_params"), b.at("best_params"));
  EXPECT_EQ(a.at("best_objective"), b.at("best_objective"));
  EXPECT_EQ(a.at("best_index"), b.at("best_index"));
  const auto evaluations = store.Evaluations(number);
  ASSERT_EQ(static_cast<int>(evaluations.size()), kBudget);
  for (int i = 0; i < kBudget; ++i)
    EXPECT_EQ(evaluations[static_cast<std::size_t>(i)].index, i + 1);
}

TEST(JobManager, TheQueueRefusesBeyondItsSizeAndCancelEndsQueuedAndRunningJobs) {
  JobStore store({});
  JobManagerOptions options;
  options.max_queued = 1;
  JobManager jobs(store, options);
  const long running = jobs.Submit(Spec(100000), "").job.number;
  auto s = jobs.Get(running);
  while (s->evaluations_done < 1) {  // running, and an evaluation made before the cancel
    s = jobs.WaitForChange(running, s->version, std::chrono::steady_clock::now() + 1s);
  }
  const long queued = jobs.Submit(Spec(5), "").job.number;
  EXPECT_THROW(jobs.Submit(Spec(5), ""), QueueFull);
  EXPECT_EQ(jobs.Cancel(queued)->job.state, JobState::kCancelled);
  EXPECT_EQ(store.Get(queued)->state, JobState::kCancelled);
  EXPECT_EQ(store.EvaluationCount(queued), 0);
  const long tagged = jobs.Submit(Spec(5), "retry-me").job.number;
  EXPECT_EQ(jobs.Submit(Spec(7), "retry-me").job.number, tagged);
  jobs.Cancel(running);
  const JobSnapshot cancelled = WaitDone(jobs, running);
  EXPECT_EQ(cancelled.job.state, JobState::kCancelled);
  EXPECT_GT(cancelled.evaluations_done, 0);
  EXPECT_LT(cancelled.evaluations_done, 100000);
  EXPECT_EQ(store.EvaluationCount(running), cancelled.evaluations_done);
  EXPECT_EQ(WaitDone(jobs, tagged).job.state, JobState::kSucceeded);
}

// A job left running in the store, as a server killed in the middle leaves it.
long LeaveRunning(JobStore& store, const JobSpec& spec, bool cancel_requested,
                  const std::string& fingerprint) {
  StoredJob job;
  job.kind = spec.kind;
  job.spec_json = JobSpecToJson(spec).dump();
  job.create_time = 1;
  job = store.Insert(job).first;
  job.state = JobState::kRunning;
  job.start_time = 2;
  job.cancel_requested = cancel_requested;
  job.fingerprint = fingerprint;
  store.Update(job);
  return job.number;
}

TEST(JobManager, AJobCancelledWhileItRanDoesNotResume) {
  const auto path = TempStore("cancelled");
  long number = 0;
  {
    JobStore store(path);
    number = LeaveRunning(store, Spec(50), true, "");
  }
  JobStore store(path);
  JobManager jobs(store, {});
  const JobSnapshot s = *jobs.Get(number);
  EXPECT_EQ(s.job.state, JobState::kCancelled);
  EXPECT_EQ(store.Get(number)->state, JobState::kCancelled);
  EXPECT_EQ(store.EvaluationCount(number), 0);
}

TEST(JobManager, AJobWhoseServerInputsChangedFailsInsteadOfResuming) {
  const auto path = TempStore("fingerprint");
  long number = 0;
  {
    JobStore store(path);
    number = LeaveRunning(store, Spec(50), false, "0123456789abcdef");  // not this plant's
  }
  JobStore store(path);
  JobManager jobs(store, {});
  const JobSnapshot s = WaitDone(jobs, number);
  EXPECT_EQ(s.job.state, JobState::kFailed);
  EXPECT_NE(s.job.error.find("changed since it started"), std::string::npos) << s.job.error;
  EXPECT_EQ(store.EvaluationCount(number), 0);
}

TEST(JobManager, BadSpecsAreRefusedNamingTheirField) {
  JobStore store({});
  JobManager jobs(store, {});
  const auto field_of = [&](const JobSpec& spec) -> std::string {
    try {
      jobs.Submit(spec, "");
    } catch (const InvalidJob& e) {
      return e.field();
    }
    return "accepted";
  };
  JobSpec s = Spec(0);
  EXPECT_EQ(field_of(s), "max_evaluations");
  s = Spec(5, "simplex");
  EXPECT_EQ(field_of(s), "algorithm");
  s = Spec(5);
  s.optimiser.max_seconds = std::nan("");
  EXPECT_EQ(field_of(s), "max_seconds");
  s = Spec(5);
  s.params_yaml = "primary: [1, 2";
  EXPECT_EQ(field_of(s), "params_yaml");
  s = Spec(5);
  s.plant_set = {"ground.no_such_key=1"};
  EXPECT_EQ(field_of(s), "plant_set");
  s = Spec(5);
  s.kind = "walk";
  EXPECT_EQ(field_of(s), "kind");
  s = Spec(4, "de");  // below a population's 5
  EXPECT_EQ(field_of(s), "max_evaluations");
  s = Spec(5);
  s.plant_set = {std::string(20000, 'x')};  // and the message does not quote it whole
  EXPECT_EQ(field_of(s), "plant_set");
  s = Spec(50);
  s.backend = "mpi";  // cobyla evaluates one at a time
  EXPECT_EQ(field_of(s), "backend");
  s = Spec(5);
  s.launches = {"sideways"};
  EXPECT_EQ(field_of(s), "launches");
  s.launches = {"drop", "drop"};
  EXPECT_EQ(field_of(s), "launches");
  s = Spec(5);
  s.optimiser.evaluation_timeout_s = -1;
  EXPECT_EQ(field_of(s), "evaluation_timeout_s");
  EXPECT_TRUE(store.List().empty());  // nothing refused was stored
}

}  // namespace
}  // namespace kurmet::tuner
