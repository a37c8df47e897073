// Waiting for a job of the tuner's manager to end (or 300 s), and stopping one part way, for
// the job tests.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>

#include "tests/temporary_directory.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::tuner::testing {

inline JobSnapshot WaitDone(const JobManager& jobs, long number) {
  using namespace std::chrono_literals;
  auto s = jobs.Get(number);
  const auto deadline = std::chrono::steady_clock::now() + 300s;
  while (s && !IsFinal(s->job.state) && std::chrono::steady_clock::now() < deadline) {
    s = jobs.WaitForChange(number, s->version, std::chrono::steady_clock::now() + 1s);
  }
  return *s;
}

using kurmet::testing::MakeTemporaryDirectory;

struct StoppedJob {
  long number = 0;
  int recorded = 0;      // evaluations in the store when the manager had shut down
  bool running = false;  // the store still has the job running (it resumes at the next start)
};

/// Submits spec to a manager over the store at path, shuts the manager down once the job has
/// done at least `evaluations` evaluations (as a server stops), and says what the store kept.
inline StoppedJob SubmitAndStopAfter(const std::filesystem::path& path, const JobSpec& spec,
                                     int evaluations) {
  using namespace std::chrono_literals;
  JobStore store(path);
  JobManager jobs(store, {});
  StoppedJob stopped;
  stopped.number = jobs.Submit(spec, "").job.number;
  auto s = jobs.Get(stopped.number);
  while (s->evaluations_done < evaluations && !IsFinal(s->job.state)) {
    s = jobs.WaitForChange(stopped.number, s->version, std::chrono::steady_clock::now() + 1s);
  }
  jobs.Shutdown();
  stopped.recorded = store.EvaluationCount(stopped.number);
  stopped.running = store.Get(stopped.number)->state == JobState::kRunning;
  return stopped;
}

}  // namespace kurmet::tuner::testing
