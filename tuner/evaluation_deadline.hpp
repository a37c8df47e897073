// The wall-clock deadline of the evaluation running on this thread
// (OptimiserSettings::evaluation_timeout_s). The run sets it around each evaluation; a
// problem's simulation asks Passed() as it goes (the runner's stop request) and, once it has
// passed, stops and returns a failed evaluation ("timed out"), which the run records as any
// other failure. Per thread, so that a batch's evaluations each have their own.
#pragma once

#include <chrono>
#include <string>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

class EvaluationDeadline {
 public:
  /// This thread's deadline is now + timeout_s for the scope (timeout_s <= 0: none); the
  /// deadline before it is restored at its end.
  explicit EvaluationDeadline(double timeout_s);
  ~EvaluationDeadline();
  EvaluationDeadline(const EvaluationDeadline&) = delete;
  EvaluationDeadline& operator=(const EvaluationDeadline&) = delete;

  /// True once the evaluation on this thread has run past its deadline.
  static bool Passed();
  /// The failure a problem reports when it stopped for the deadline.
  static std::string Failure();

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point previous_deadline_;
  double previous_timeout_s_;
};

/// Evaluates the problem at r.x and r.seed within timeout_s (0: none), timing it: fills
/// r.evaluation and r.duration_s. What a run and an MPI worker do with each evaluation.
void EvaluateWithin(const Problem& problem, double timeout_s, EvaluationRecord& r);

}  // namespace kurmet::tuner
