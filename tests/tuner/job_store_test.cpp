// The tuner's SQLite store: evaluations (and their residuals) read back bit for bit, a
// schema 1 database keeps its evaluations as it gains the residuals, a retried request id is
// the same job, a file keeps its jobs across reopening, and a file that is not a tuner
// database is an error naming it.
#include "tuner/job_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "tests/temporary_directory.hpp"

namespace kurmet::tuner {
namespace {

std::filesystem::path TempPath(const std::string& stem) {
  return kurmet::testing::MakeTemporaryDirectory("job-store-" + stem) / "tuner.sqlite";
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
  // A least-squares problem's residuals, bit for bit too (NaN and -0.0 among them).
  if (index == 1) r.evaluation.residuals = {1.5, -0.0, std::nan("3"), 1e-310};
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
    ASSERT_EQ(got.evaluation.residuals.size(), want.evaluation.residuals.size());
    if (!want.evaluation.residuals.empty()) {  // memcmp must not see an empty vector's null
      EXPECT_EQ(std::memcmp(got.evaluation.residuals.data(), want.evaluation.residuals.data(),
                            want.evaluation.residuals.size() * sizeof(double)),
                0);
    }
  }
}

// A database written by a build of schema 1 (no residuals): its jobs and evaluations read
// as they were, with no residuals, and new evaluations store theirs.
TEST(JobStore, ASchemaOneDatabaseGainsTheResidualsColumnAndKeepsItsEvaluations) {
  const auto path = TempPath("schema1");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    const char* schema1 = R"sql(
CREATE TABLE jobs(number INTEGER PRIMARY KEY AUTOINCREMENT, request_id TEXT UNIQUE,
  kind TEXT NOT NULL, spec TEXT NOT NULL, state TEXT NOT NULL, create_time REAL NOT NULL,
  start_time REAL NOT NULL DEFAULT 0, end_time REAL NOT NULL DEFAULT 0,
  resumes INTEGER NOT NULL DEFAULT 0, result TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '', cancel_requested INTEGER NOT NULL DEFAULT 0,
  fingerprint TEXT NOT NULL DEFAULT '');
CREATE TABLE evaluations(job INTEGER NOT NULL REFERENCES jobs(number), idx INTEGER NOT NULL,
  x BLOB NOT NULL, seed INTEGER NOT NULL, ok INTEGER NOT NULL, failure TEXT NOT NULL,
  objective BLOB NOT NULL, constraints BLOB NOT NULL, metrics TEXT NOT NULL,
  duration_s REAL NOT NULL, PRIMARY KEY(job, idx));
INSERT INTO jobs(kind, spec, state, create_time) VALUES('jump', '{}', 'succeeded', 1.0);
INSERT INTO evaluations VALUES(1, 1, x'000000000000f03f', 7, 1, '', x'000000000000e03f', x'',
  '[["primary_height_m", 0.84]]', 0.5);
PRAGMA user_version=1;)sql";
    ASSERT_EQ(sqlite3_exec(db, schema1, nullptr, nullptr, nullptr), SQLITE_OK)
        << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  {
    JobStore store(path);
    const auto old = store.Evaluations(1);
    ASSERT_EQ(old.size(), 1u);
    EXPECT_EQ(old[0].x, std::vector<double>{1.0});
    EXPECT_EQ(old[0].evaluation.objective, 0.5);
    EXPECT_TRUE(old[0].evaluation.residuals.empty());
    EXPECT_EQ(store.Get(1)->kind, "jump");
    store.AppendEvaluation(1, Record(2));
    EvaluationRecord with_residuals = Record(1);
    with_residuals.index = 3;
    store.AppendEvaluation(1, with_residuals);
  }
  JobStore reopened(path);  // now schema 2, opened again
  const auto back = reopened.Evaluations(1);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].evaluation.residuals.size(), 4u);
  EXPECT_EQ(back[2].evaluation.residuals[0], 1.5);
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
