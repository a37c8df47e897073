// Evaluates a job's batches on OpenMPI workers: launches `LAUNCHER... -np N+1 kurmet-worker`
// as a child process (mpirun on this machine, or with a hostfile, or under Slurm: the
// launcher is the lab's), sends it the job's spec, then each request on its stdin and reads
// each result from its stdout as it ends (tuner/evaluation_wire.hpp). Rank 0 of the MPI job
// relays; ranks 1..N rebuild the job's problem from the spec and evaluate. The results are
// the workers' evaluations of the same problem, bit for bit those of the thread pool. The
// workers end when their stdin closes: when this object goes, or when the server dies.
#pragma once

#include <sys/types.h>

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
};

class MpiEvaluator {
 public:
  /// Starts the MPI job; throws std::runtime_error if it cannot be started.
  MpiEvaluator(const MpiLaunch& launch, const JobSpec& spec, const JobEnvironment& environment);
  ~MpiEvaluator();
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  /// Evaluates each record (index, seed and x set), calling finished as each result
  /// arrives. Throws std::runtime_error if the MPI job ends or answers out of turn.
  void Evaluate(const std::vector<EvaluationRecord*>& records,
                const std::function<void(EvaluationRecord&)>& finished);

 private:
  pid_t pid_ = -1;
  int to_relay_ = -1;
  int from_relay_ = -1;
};

/// The job's spec and environment as the worker reads them (one JSON document).
std::string WorkerSpec(const JobSpec& spec, const JobEnvironment& environment);
/// Reads them back; throws std::runtime_error.
void ParseWorkerSpec(const std::string& text, JobSpec& spec, JobEnvironment& environment);

}  // namespace kurmet::tuner
