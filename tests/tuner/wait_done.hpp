// Waiting for a job of the tuner's manager to end (or 300 s), for the job tests.
#pragma once

#include <chrono>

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

}  // namespace kurmet::tuner::testing
