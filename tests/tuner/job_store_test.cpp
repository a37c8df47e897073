// The tuner's SQLite store: evaluations read back bit for bit, a retried request id is the
// same job, a file keeps its jobs across reopening, and a file that is not a tuner
// database is an error naming it.
#include "tuner/job_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace kurmet::tuner {
namespace {

std::filesystem::path TempPath(const std::string& stem) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kurmet-job-store-" + stem + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir / "tuner.sqlite";
}

EvaluationRecord Record(int index) {
  EvaluationRecord r;
  r.index = index;
  r.x = {0.1 * index, 1.0 / 3.0, -0.0, 1e-300};
  r.seed = 0xfedcba9876543210ULL + static_cast<std::uint64_t>(index);  // above INT64_MAX
  r.evaluation.ok = index % 2 == 1;
  r.evaluation.failure = r.evaluation.ok ? "" : "diverged";
  // A NaN objective (a problem that returned one) is stored and read back bit for bit.
  r.evaluation.objective = index == 3 ? std::nan("7") : -0.8437 * index;
  // A failed evaluation has no constraint values.
  if (r.evaluation.ok) r.evaluation.constraints = {std::nextafter(0.0, 1.0), -2.5};
  r.evaluation.metrics = {{"primary_height_m", 0.8437}, {"undefined", std::nan("")}};
  r.duration_s = 0.0123;
  return r;
}

TEST(JobStore, EvaluationsReadBackBitForBit) {
  JobStore store({});
  StoredJob job;
  job.kind = "jump";
  job.spec_json = "{}";
  const long number = store.Insert(job).first.number;
  ASSERT_TRUE(Record(2).evaluation.constraints.empty());
  for (int i = 1; i <= 3; ++i) store.AppendEvaluation(number, Record(i));
  EXPECT_THROW(store.AppendEvaluation(number, Record(2)), std::runtime_error);
  const auto back = store.Evaluations(number);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(store.EvaluationCount(number), 3);
  for (int i = 1; i <= 3; ++i) {
    const EvaluationRecord want = Record(i), &got = back[static_cast<std::size_t>(i) - 1];
    EXPECT_EQ(got.index, i);
    EXPECT_EQ(got.seed, want.seed);
    ASSERT_EQ(got.x.size(), want.x.size());
    EXPECT_EQ(std::memcmp(got.x.data(), want.x.data(), want.x.size() * sizeof(double)), 0);
    EXPECT_TRUE(std::signbit(got.x[2]));  // -0.0 stays negative zero
    EXPECT_EQ(got.evaluation.ok, want.evaluation.ok);
    EXPECT_EQ(got.evaluation.failure, want.evaluation.failure);
    EXPECT_EQ(std::memcmp(&got.evaluation.objective, &want.evaluation.objective, sizeof(double)),
              0);
    EXPECT_EQ(got.evaluation.constraints, want.evaluation.constraints);
    ASSERT_EQ(got.evaluation.metrics.size(), 2u);
    EXPECT_EQ(got.evaluation.metrics[0], want.evaluation.metrics[0]);
    EXPECT_TRUE(std::isnan(got.evaluation.metrics[1].second));
    EXPECT_EQ(got.duration_s, want.duration_s);
  }
}

TEST(JobStore, ARetriedRequestIdIsTheSameJobAndAFileKeepsItsJobs) {
  const auto path = TempPath("retry");
  long first = 0;
  {
    JobStore store(path);
    StoredJob job;
    job.kind = "jump";
    job.spec_json = R"({"a":1})";
    job.request_id = "lab-42";
    const auto [inserted, is_new] = store.Insert(job);
    EXPECT_TRUE(is_new);
    first = inserted.number;
    job.spec_json = R"({"a":2})";
    const auto [again, again_new] = store.Insert(job);
    EXPECT_FALSE(again_new);
    EXPECT_EQ(again.number, first);
    EXPECT_EQ(again.spec_json, R"({"a":1})");  // the first submit's
    StoredJob other = job;
    other.request_id.clear();
    EXPECT_NE(store.Insert(other).first.number, first);
    StoredJob done = *store.Get(first);
    done.state = JobState::kSucceeded;
    done.result_json = "{}";
    store.Update(done);
    store.AppendEvaluation(first, Record(1));
  }
  JobStore reopened(path);
  const auto jobs = reopened.List();
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].number, first);
  EXPECT_EQ(jobs[0].state, JobState::kSucceeded);
  EXPECT_EQ(jobs[0].request_id, "lab-42");
  EXPECT_EQ(reopened.EvaluationCount(first), 1);
}

TEST(JobStore, OneProcessAtATimeHoldsAFile) {
  const auto path = TempPath("lock");
  {
    JobStore first(path);
    try {
      JobStore second(path);  // as a second server on the same --data-dir would
      FAIL() << "opened twice";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
    }
  }
  JobStore after(path);  // the first one gone, the file opens again
  EXPECT_TRUE(after.List().empty());
}

TEST(JobStore, AFileThatIsNotATunerDatabaseIsAnErrorNamingIt) {
  const auto path = TempPath("garbage");
  std::ofstream(path) << "this is not an SQLite database, only some text that looks like none";
  try {
    JobStore store(path);
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::filesystem::file_size(path), 67u);  // and it is left as it was
}

}  // namespace
}  // namespace kurmet::tuner
