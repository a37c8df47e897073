#include "tuner/run_book.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace kurmet::tuner {
namespace {

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

double PenalisedObjective(const Evaluation& e) {
  if (!e.ok) return kFailedObjective;
  double positive = 0;
  for (double c : e.constraints) positive += std::max(0.0, c);
  return e.objective + kPenaltyWeight * positive * positive;
}

bool Better(const EvaluationRecord& a, const EvaluationRecord& b) {
  const double va = Violation(a.evaluation), vb = Violation(b.evaluation);
  const bool fa = va <= 0.0, fb = vb <= 0.0;
  if (fa != fb) return fa;
  if (fa) return a.evaluation.objective < b.evaluation.objective;
  return va < vb;
}

RunBook::RunBook(const Problem& problem, const OptimiserSettings& settings,
                 const OptimiseHooks& hooks)
    : problem_(problem),
      settings_(settings),
      hooks_(hooks),
      constraint_count_(problem.constraint_names().size()) {
  for (const EvaluationRecord& r : hooks.recorded) recorded_[r.index] = &r;
}

EvaluationRecord RunBook::Begin(const std::vector<double>& x) {
  EvaluationRecord r;
  r.index = ++begun_;
  r.x = x;
  r.seed = EvaluationSeed(settings_.seed, r.index);
  const auto found = recorded_.find(r.index);
  if (found != recorded_.end()) {
    const EvaluationRecord& old = *found->second;
    if (old.seed != r.seed || !SameBits(old.x, x)) {
      throw std::runtime_error("recorded evaluation " + std::to_string(old.index) +
                               " is not the one this run asks for (other settings, problem or "
                               "configuration): it cannot be resumed");
    }
    r = old;
    r.replayed = true;
  }
  return r;
}

void RunBook::CheckBudget(int pending) const {
  if (settings_.max_seconds > 0 && seconds_used_ >= settings_.max_seconds) {
    throw StopRequest{"max time"};
  }
  if (begun_ - pending >= settings_.max_evaluations) throw StopRequest{"max evaluations"};
  const auto& history = result_.history;
  if (!history.empty() && Violation(result_.best.evaluation) <= 0.0 &&
      result_.best.evaluation.objective <= settings_.target_objective) {
    throw StopRequest{"target reached"};
  }
  if (settings_.max_stall_evaluations > 0 && !history.empty() &&
      static_cast<int>(history.size()) - result_.best.index >= settings_.max_stall_evaluations) {
    throw StopRequest{"no improvement"};
  }
  if (hooks_.cancelled && hooks_.cancelled()) throw StopRequest{"cancelled"};
}

void RunBook::Evaluate(EvaluationRecord& r) const {
  const auto start = std::chrono::steady_clock::now();
  r.evaluation = problem_.Evaluate(r.x, r.seed);
  r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Finished(r);
}

void RunBook::Finished(const EvaluationRecord& r) const {
  if (!hooks_.finished) return;
  std::lock_guard lock(finished_mutex_);
  hooks_.finished(r);
}

const EvaluationRecord& RunBook::Finish(EvaluationRecord r) {
  seconds_used_ += r.duration_s;
  Evaluation& e = r.evaluation;
  if (e.ok && e.constraints.size() != constraint_count_) {
    e.ok = false;
    e.failure = "the problem returned the wrong number of constraints";
  }
  bool finite = std::isfinite(e.objective);
  for (double c : e.constraints) finite = finite && std::isfinite(c);
  if (e.ok && !finite) {
    e.ok = false;
    e.failure = "the objective or a constraint is not a finite number";
  }
  result_.history.push_back(std::move(r));
  const EvaluationRecord& latest = result_.history.back();
  if (result_.history.size() == 1 || Better(latest, result_.best)) result_.best = latest;
  if (hooks_.progress) hooks_.progress(latest, result_.best);
  return latest;
}

OptimiseResult RunBook::TakeResult(std::string stop_reason) {
  OptimiseResult r = std::move(result_);
  r.stop_reason = std::move(stop_reason);
  r.evaluations = static_cast<int>(r.history.size());
  r.feasible = r.evaluations > 0 && Violation(r.best.evaluation) <= 0.0;
  return r;
}

}  // namespace kurmet::tuner
