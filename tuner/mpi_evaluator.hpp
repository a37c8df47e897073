// Evaluates a job's batches on OpenMPI workers: launches `LAUNCHER... -np N+1 kurmet-worker`
// as a child process in a process group of its own (the launcher is mpirun or mpiexec, with
// the lab's options: a hostfile, or run inside a Slurm allocation), sends it the job's
// spec, then each request on its stdin, and reads each result from its stdout as it ends
// (tuner/evaluation_wire.hpp). Rank 0 of the MPI job relays; ranks 1..N rebuild the job's
// problem from the spec and evaluate. The results are the workers' evaluations of the same
// problem, bit for bit those of the thread pool. The workers end when their stdin closes:
// when this object goes (which then waits a bounded time and kills the process group), or
// when the server dies.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "tuner/job_problem.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

struct MpiLaunch {
  std::vector<std::string> launcher = {"mpirun"};  // and its options
  std::string worker_path;                         // kurmet-worker
  int workers = 2;                                 // evaluating ranks
  double exit_grace_s = 5;  // how long the MPI job gets to end before it is killed
};

class MpiEvaluator {
 public:
  /// Starts the MPI job; throws std::runtime_error if it cannot be started.
  MpiEvaluator(const MpiLaunch& launch, const JobSpec& spec, const JobEnvironment& environment);
  ~MpiEvaluator();
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  /// Evaluates each record (index, seed and x set), calling finished as each result
  /// arrives. Throws std::runtime_error if the MPI job ends or answers out of turn, and
  /// StopRequest{"cancelled"} (tuner/run_book.hpp) when cancelled() turns true while it
  /// waits (looked at every 0.2 s). After a throw the MPI job is stopped: no later call
  /// evaluates.
  void Evaluate(const std::vector<EvaluationRecord*>& records,
                const std::function<void(EvaluationRecord&)>& finished,
                const std::function<bool()>& cancelled = {});

 private:
  void Stop();

  std::chrono::steady_clock::duration exit_grace_;
  pid_t pid_ = -1;
  int to_relay_ = -1;
  int from_relay_ = -1;
  std::string spec_;  // sent before the first request
  bool spec_sent_ = false;
};

/// The job's spec and environment as the worker reads them (one JSON document).
std::string WorkerSpec(const JobSpec& spec, const JobEnvironment& environment);
/// Reads them back; throws std::runtime_error.
void ParseWorkerSpec(const std::string& text, JobSpec& spec, JobEnvironment& environment);

}  // namespace kurmet::tuner
