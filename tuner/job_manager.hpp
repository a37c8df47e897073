// The tuner's jobs: a queue, a fixed number of job threads (never the RPC threads), and the
// store. A submitted job waits in the queue (at most max_queued; then QueueFull), runs on
// a job thread with its own problem (tuner/job_problem.hpp), appends every evaluation to
// the store as it finishes, and ends succeeded (its budget spent or the algorithm
// converged), failed (its problem or record would not run) or cancelled. Jobs that were
// queued or running when the server stopped, by an orderly shutdown or by kill -9, are
// queued again when a manager starts on the same store and resume from their recorded
// evaluations, none of which runs again; unless they were cancelled, or the server's inputs
// for them changed (then they fail). A job's state is committed to the store before it is
// shown. Thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tuner/job_problem.hpp"
#include "tuner/job_spec.hpp"
#include "tuner/job_store.hpp"

namespace kurmet::tuner {

struct JobManagerOptions {
  int max_concurrent = 1;  // jobs running at once, each on its own thread
  int max_queued = 16;     // jobs waiting; a submit beyond is refused
  JobEnvironment environment;
};

/// The queue is full: the message says how many wait and the limit.
class QueueFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A submit after Shutdown began.
class ShuttingDown : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A job as it is now.
struct JobSnapshot {
  StoredJob job;
  JobSpec spec;
  std::string name;              // "operations/tune-<number>"
  int evaluations_done = 0;      // recorded, including those replayed on a resume
  int evaluations_replayed = 0;  // taken from the record when the job last resumed
  bool has_best = false;
  double best_objective = 0;
  bool best_feasible = false;
  std::vector<std::pair<std::string, double>> best_metrics;
  double evaluation_seconds = 0;  // time spent evaluating, over every run of the job
  double run_wall_seconds = 0;    // wall time since the job last started or resumed
  long version = 0;               // grows with every change
};

class JobManager {
 public:
  /// Loads the store's jobs, queues the unfinished ones again (oldest first) and starts
  /// the job threads.
  JobManager(JobStore& store, JobManagerOptions options);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  /// Queues a job, or returns the existing one submitted with the same request_id (then
  /// the spec is not looked at). Throws InvalidJob (the spec, its kind's inputs),
  /// QueueFull, ShuttingDown, or std::runtime_error (the server's own inputs do not load).
  JobSnapshot Submit(const JobSpec& spec, const std::string& request_id);
  std::optional<JobSnapshot> Get(long number) const;
  /// Every job, oldest first.
  std::vector<JobSnapshot> List() const;
  /// A queued job ends cancelled at once; a running one after its current evaluation (a
  /// population search: its current batch). The cancel is stored, so a job cancelled while
  /// it runs does not resume after a restart. A finished job stays as it is. nullopt: no
  /// such job.
  std::optional<JobSnapshot> Cancel(long number);
  /// The job once its version is above after_version or it is finished, or as it is at
  /// the deadline. nullopt: no such job.
  std::optional<JobSnapshot> WaitForChange(long number, long after_version,
                                           std::chrono::steady_clock::time_point deadline) const;
  /// The job's evaluations so far, by index: those after after_index, at most limit (0: all).
  std::vector<EvaluationRecord> Evaluations(long number, int after_index = 0, int limit = 0) const;
  const JobEnvironment& environment() const;
  /// Shutdown has begun.
  bool stopping() const;

  /// Stops the job threads: a running job stops after its current evaluation and stays
  /// running in the store, to resume at the next start. Idempotent.
  void Shutdown();

  /// "operations/tune-<number>", and back (nullopt: not a job's name).
  static std::string NameOf(long number);
  static std::optional<long> NumberOf(const std::string& name);

 private:
  struct Entry {
    JobSnapshot snapshot;
    std::atomic<bool> cancel_requested{false};
  };
  void Work();
  void Run(Entry& entry);
  void Publish(Entry& entry, const std::function<void(JobSnapshot&)>& change);
  /// Writes the job's row; a failure is logged, not thrown.
  void Commit(const StoredJob& job);

  JobStore& store_;
  const JobManagerOptions options_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<long, std::unique_ptr<Entry>> jobs_;
  std::deque<long> queue_;
  bool stopping_ = false;
  std::atomic<bool> stop_jobs_{false};
  std::vector<std::thread> threads_;
};

}  // namespace kurmet::tuner
