#include "tuner/evaluation_deadline.hpp"

#include <cstdio>

namespace kurmet::tuner {
namespace {

thread_local std::chrono::steady_clock::time_point t_deadline =
    std::chrono::steady_clock::time_point::max();
thread_local double t_timeout_s = 0;

}  // namespace

EvaluationDeadline::EvaluationDeadline(double timeout_s)
    : previous_deadline_(t_deadline), previous_timeout_s_(t_timeout_s) {
  t_timeout_s = timeout_s > 0 ? timeout_s : 0;
  t_deadline = timeout_s > 0 ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(timeout_s))
                             : Clock::time_point::max();
}

EvaluationDeadline::~EvaluationDeadline() {
  t_deadline = previous_deadline_;
  t_timeout_s = previous_timeout_s_;
}

bool EvaluationDeadline::Passed() {
  return t_deadline != Clock::time_point::max() && Clock::now() >= t_deadline;
}

std::string EvaluationDeadline::Failure() {
  char text[96];
  std::snprintf(text, sizeof text, "timed out: the evaluation ran longer than %g s", t_timeout_s);
  return text;
}

void EvaluateWithin(const Problem& problem, double timeout_s, EvaluationRecord& r) {
  const auto start = std::chrono::steady_clock::now();
  {
    const EvaluationDeadline deadline(timeout_s);
    r.evaluation = problem.Evaluate(r.x, r.seed);
  }
  r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace kurmet::tuner
