// The tuner's jobs and every evaluation they made, in one SQLite database in WAL mode
// (DIR/tuner.sqlite, or in memory), used by one process at a time. Each evaluation is its own
// committed transaction: it is the job's checkpoint, what a job resumed after the server was killed
// replays instead of evaluating again (tuner/optimiser.hpp). WAL with synchronous=NORMAL loses
// nothing committed when the process dies (kill -9); only a power cut may lose the last
// evaluations, which the resumed job then runs again. Thread-safe: one connection, one
// mutex.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

struct sqlite3;

namespace kurmet::tuner {

enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };

/// "queued", "running", "succeeded", "failed", "cancelled".
const char* JobStateName(JobState state);
std::optional<JobState> JobStateFromName(const std::string& name);
bool IsFinal(JobState state);

struct StoredJob {
  long number = 0;         // the job's name is "operations/tune-<number>"
  std::string request_id;  // empty: none
  std::string kind;        // "jump"
  std::string spec_json;   // the job's spec (tuner/job_spec.hpp), as submitted
  JobState state = JobState::kQueued;
  double create_time = 0, start_time = 0, end_time = 0;  // seconds since 1970; 0: not yet
  int resumes = 0;                // times the job was resumed after a restart
  std::string result_json;        // when succeeded
  std::string error;              // when failed or cancelled
  bool cancel_requested = false;  // a cancel arrived while it ran: it does not resume
  // The inputs the job resolved when it first started (tuner/job_problem.hpp): a resume on
  // other inputs is refused.
  std::string fingerprint;
};

class JobStore {
 public:
  /// path empty: an in-memory database. Throws std::runtime_error naming the file if it
  /// cannot be opened, is not a tuner database, or is in use by another process (an
  /// exclusive lock on path + ".lock" is held while the store exists).
  explicit JobStore(const std::filesystem::path& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  /// Inserts a new job (its number is assigned). If job.request_id is not empty and a job
  /// with it exists, inserts nothing and returns that job instead; second is true when
  /// the job is new.
  std::pair<StoredJob, bool> Insert(StoredJob job);
  std::optional<StoredJob> Get(long number) const;
  /// Every job, oldest first.
  std::vector<StoredJob> List() const;
  /// Writes the job's state, times, resumes, result and error.
  void Update(const StoredJob& job);

  /// Appends one evaluation of the job, committed when this returns. Throws if the index
  /// is already recorded (an evaluation is never stored twice).
  void AppendEvaluation(long job, const EvaluationRecord& record);
  /// The job's evaluations by index from 1: those after after_index, at most limit of them
  /// (0: all).
  std::vector<EvaluationRecord> Evaluations(long job, int after_index = 0, int limit = 0) const;
  int EvaluationCount(long job) const;

 private:
  void Execute(const char* sql) const;
  sqlite3* db_ = nullptr;
  std::string path_;
  int lock_fd_ = -1;
  mutable std::mutex mutex_;
};

}  // namespace kurmet::tuner
