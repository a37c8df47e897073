#include "tuner/run_book.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tuner/batch_evaluator.hpp"
#include "tuner/evaluation_deadline.hpp"
#include "tuner/pareto_front.hpp"

namespace kurmet::tuner {
namespace {

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

double Penalty(const Evaluation& e) {
  double positive = 0;
  for (double c : e.constraints) positive += std::max(0.0, c);
  return kPenaltyWeight * positive * positive;
}

double PenalisedObjective(const Evaluation& e) {
  if (!e.ok) return kFailedObjective;
  return e.objective + Penalty(e);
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
  EvaluateWithin(problem_, settings_.evaluation_timeout_s, r);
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
  std::vector<double> objectives;
  if (e.ok && !settings_.extra_objectives.empty() &&
      !ObjectiveVector(e, settings_.extra_objectives, &objectives, &e.failure)) {
    e.ok = false;
  }
  result_.history.push_back(std::move(r));
  const EvaluationRecord& latest = result_.history.back();
  if (result_.history.size() == 1 || Better(latest, result_.best)) result_.best = latest;
  if (hooks_.progress) hooks_.progress(latest, result_.best);
  return latest;
}

std::vector<const EvaluationRecord*> RunBook::RunBatch(
    const std::vector<std::vector<double>>& points, int workers, bool only_when_cancelled) {
  std::vector<EvaluationRecord> batch;
  std::vector<std::size_t> to_run;
  batch.reserve(points.size());
  for (const std::vector<double>& x : points) {
    batch.push_back(Begin(x));
    if (!batch.back().replayed) to_run.push_back(batch.size() - 1);
  }
  if (!to_run.empty()) {
    try {
      if (!only_when_cancelled) {
        CheckBudget(static_cast<int>(to_run.size()));
      } else if (hooks_.cancelled && hooks_.cancelled()) {
        throw StopRequest{"cancelled"};
      }
    } catch (const StopRequest&) {
      begun_ -= static_cast<int>(batch.size());  // a refused batch takes no indices
      throw;
    }
    if (hooks_.batch_evaluator) {
      std::vector<EvaluationRecord*> elsewhere;
      for (std::size_t k : to_run) elsewhere.push_back(&batch[k]);
      hooks_.batch_evaluator(elsewhere, [&](EvaluationRecord& r) { Finished(r); });
    } else {
      ParallelFor(static_cast<int>(to_run.size()), workers,
                  [&](int i) { Evaluate(batch[to_run[static_cast<std::size_t>(i)]]); });
    }
  }
  // Pointers once every record is in: the history may grow (and move) while they go in.
  const std::size_t first = result_.history.size();
  for (EvaluationRecord& r : batch) Finish(std::move(r));
  std::vector<const EvaluationRecord*> finished;
  for (std::size_t k = first; k < result_.history.size(); ++k)
    finished.push_back(&result_.history[k]);
  return finished;
}

OptimiseResult RunBook::TakeResult(std::string stop_reason) {
  OptimiseResult r = std::move(result_);
  r.stop_reason = std::move(stop_reason);
  r.evaluations = static_cast<int>(r.history.size());
  r.feasible = r.evaluations > 0 && Violation(r.best.evaluation) <= 0.0;
  return r;
}

}  // namespace kurmet::tuner
