// The bookkeeping every optimiser backend shares (tuner/optimiser.hpp): each evaluation's
// index and seed, the recorded evaluation it replays, the budgets that stop a run, the
// check of what the problem returned, the history, the best and the progress hook.
// Internal to tuner/.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

/// What an algorithm without native constraints minimises: objective + kPenaltyWeight x
/// (sum of the positive constraint values)^2 (Penalty, added to every objective of a
/// multi-objective run); a failed evaluation is kFailedObjective (on every objective).
inline constexpr double kPenaltyWeight = 1e4;
inline constexpr double kFailedObjective = 1e6;  // above any objective of a run that completes
double Penalty(const Evaluation& e);
double PenalisedObjective(const Evaluation& e);

/// Thrown by RunBook::CheckBudget: a stop the run asks for itself ("max time",
/// "cancelled", ...), as opposed to an algorithm's own end.
struct StopRequest {
  std::string reason;
};

/// The feasible one (every constraint at or below 0, exactly) of least objective beats any
/// other; between infeasible ones, the least violation.
bool Better(const EvaluationRecord& a, const EvaluationRecord& b);

class RunBook {
 public:
  RunBook(const Problem& problem, const OptimiserSettings& settings, const OptimiseHooks& hooks);

  /// The next evaluation's index, seed and x; replayed (with its recorded evaluation) when
  /// the record holds that index. Throws std::runtime_error if the record's x or seed
  /// differ from this run's, bit for bit.
  EvaluationRecord Begin(const std::vector<double>& x);
  /// Throws StopRequest when a budget is spent, a target reached or the run cancelled;
  /// called before evaluations that would run. pending: evaluations begun and not finished.
  void CheckBudget(int pending = 0) const;
  /// Runs the problem on r (x and seed set), timing it, then calls the finished hook. Safe
  /// to call from several threads at once.
  void Evaluate(EvaluationRecord& r) const;
  /// Calls the finished hook (one call at a time) for an evaluation that ran elsewhere.
  void Finished(const EvaluationRecord& r) const;
  const OptimiseHooks& hooks() const { return hooks_; }
  /// Checks what the problem returned (the number of constraints, finite values, the
  /// metrics settings.extra_objectives name), then appends r to the history, updates the
  /// best and calls progress. Calls must come in index order.
  const EvaluationRecord& Finish(EvaluationRecord r);

  /// Begins an evaluation for each point, runs those the record does not hold in one batch
  /// (the batch_evaluator hook, else `workers` threads), then finishes them in index order;
  /// returns them as they stand in the history. Throws StopRequest before running any when a
  /// budget is spent (only_when_cancelled: only when the run is cancelled, for a batch the
  /// backend kept room for after its stop).
  std::vector<const EvaluationRecord*> RunBatch(const std::vector<std::vector<double>>& points,
                                                int workers, bool only_when_cancelled = false);

  /// The result so far (evaluations, feasible filled in).
  OptimiseResult TakeResult(std::string stop_reason);
  const OptimiseResult& result() const { return result_; }

 private:
  const Problem& problem_;
  const OptimiserSettings& settings_;
  const OptimiseHooks& hooks_;
  std::size_t constraint_count_;
  std::map<int, const EvaluationRecord*> recorded_;
  OptimiseResult result_;
  int begun_ = 0;
  double seconds_used_ = 0;
  mutable std::mutex finished_mutex_;
};

}  // namespace kurmet::tuner
