// One optimiser interface over NLopt's local (COBYLA, BOBYQA, Nelder-Mead) and global
// (ISRES, ESCH, CRS2, DIRECT) algorithms, pagmo2's population searches (tuner/
// population_search.hpp) and Ipopt (tuner/ipopt_search.hpp, least squares among others).
// COBYLA, ISRES, gaco and Ipopt take the constraints natively; the others
// see a penalised objective, objective + 1e4 x (sum of the positive constraint values)^2,
// and a failed evaluation as 1e6. NLopt's evaluations run one at a time in its order; a
// population's generations and Ipopt's differences run in batches on settings.workers
// threads. Each evaluation gets the seed
// (settings.seed, index) derives and its result its index's place, so a run is reproducible
// and the same for any number of workers. The best evaluation is the feasible one (every constraint
// at or below 0, exactly) of least objective, else the one of least violation. A non-finite
// objective or constraint makes a failed evaluation; an exception from the problem or a hook stops
// the search and comes out of Optimise.
//
// Multi-objective: nsga2 minimises the problem's objective and settings.extra_objectives
// (metrics the problem reports; a leading '-' maximises one) together, each penalised as
// above (a failed evaluation: 1e6 on every one). Its result's pareto_front lists the
// non-dominated feasible evaluations of the run; its best is, as for any run, the feasible
// one of least (first) objective.
//
// Resuming: NLopt's algorithms are deterministic given their seed and the values they are
// given, so a run handed the evaluations an earlier run of the same settings recorded asks
// for the same points again; it takes those answers from the record, without evaluating,
// and goes on from where the record ends. NLopt's generator is thread-local (libnlopt is
// built with it), so runs on different threads do not disturb each other.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tuner/problem.hpp"

namespace kurmet::tuner {

struct OptimiserSettings {
  std::string algorithm = "cobyla";  // one of Algorithms()
  int max_evaluations = 200;
  // 0: no limit. The time spent evaluating (the sum of duration_s, recorded evaluations
  // included), so that a resumed run has only what the first one left.
  double max_seconds = 0;
  // Stop once a feasible evaluation reaches this objective (NaN: no target).
  double target_objective = std::numeric_limits<double>::quiet_NaN();
  // Stop after this many evaluations in a row without a better best (0: never).
  int max_stall_evaluations = 0;
  // An evaluation that runs longer than this (wall time, s) stops and is a failed one (0: no
  // limit); the problem's simulation asks EvaluationDeadline (tuner/evaluation_deadline.hpp).
  // A timed-out evaluation is recorded as failed, so a resumed run replays it as such.
  double evaluation_timeout_s = 0;
  std::uint64_t seed = 1;
  int workers = 1;     // threads evaluating a population's batch; 0: every core
  int population = 0;  // a population search's size; 0: its default
  // A local algorithm's first steps: this fraction of each parameter's bound range.
  double initial_step_fraction = 0.1;
  double constraint_tolerance = 1e-6;  // NLopt's, for its iterates (not the report's)
  // A multi-objective search's (nsga2's) further objectives, after the problem's own: each
  // a metric the problem reports (Evaluation::metrics) by name, minimised ("peak_current_a"),
  // or maximised with a leading '-' ("-smallest_joint_margin_rad"). nsga2 needs at least
  // one; the other algorithms take none. An evaluation that does not report one, or reports
  // it not finite, is a failed one.
  std::vector<std::string> extra_objectives;
};

struct EvaluationRecord {
  int index = 0;  // 1-based, in the order they ran
  std::vector<double> x;
  std::uint64_t seed = 0;
  Evaluation evaluation;
  double duration_s = 0;  // wall time of the evaluation
  bool replayed = false;  // taken from OptimiseHooks::recorded, not evaluated in this run
};

struct OptimiseResult {
  EvaluationRecord best;
  bool feasible = false;  // best satisfies every constraint
  int evaluations = 0;
  // "max evaluations", "max time", "target reached", "no improvement", "converged",
  // "round-off limited", "cancelled", "stopped"
  std::string stop_reason;
  std::vector<EvaluationRecord> history;
  // A multi-objective run's Pareto front: the indices (EvaluationRecord::index) of the
  // non-dominated feasible evaluations of the whole history, in ascending first objective
  // (tuner/pareto_front.hpp). Empty for a single-objective run.
  std::vector<int> pareto_front;
  // A least-squares run's (Ipopt's) Jacobian of the residuals at best.x, by forward
  // differences: column j is d(residuals)/d(x_j), in x's units. Empty when it was not
  // computed (another algorithm, or the budget ended first).
  std::vector<std::vector<double>> residual_jacobian;
};

struct OptimiseHooks {
  /// After each evaluation (run or replayed), with it and the best so far.
  std::function<void(const EvaluationRecord& latest, const EvaluationRecord& best)> progress;
  /// Evaluations 1, 2, ... of an earlier run of the same problem and settings: evaluation i
  /// is recorded[i - 1] when there is one, after checking that its x and seed are those this
  /// run asks for, bit for bit (else std::runtime_error: the record is not of this run).
  std::vector<EvaluationRecord> recorded;
  /// Asked before each evaluation (or batch) that would run; true ends the search
  /// ("cancelled").
  std::function<bool()> cancelled;
  /// Called as each evaluation that ran ends, before progress, possibly from a worker
  /// thread and out of index order (one call at a time): where a job records it, so that a
  /// batch cut short by a kill loses only the evaluations still running.
  std::function<void(const EvaluationRecord&)> finished;
  /// Evaluates a population's batch in place of the thread pool (the MPI workers): fills
  /// each record's evaluation and duration (index, seed and x are set), calling done as
  /// each ends.
  std::function<void(const std::vector<EvaluationRecord*>& batch,
                     const std::function<void(EvaluationRecord&)>& done)>
      batch_evaluator;
};

/// A setting outside its allowed range: field() names it ("max_evaluations", ...), what()
/// is "field: the value and the allowed range", cut to kMaxMessage characters (a job's
/// message may quote what a client sent).
class InvalidSetting : public std::invalid_argument {
 public:
  InvalidSetting(std::string field, const std::string& message)
      : std::invalid_argument(Cut(field + ": " + message)), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  static constexpr std::size_t kMaxMessage = 400;
  static std::string Cut(const std::string& m) {
    return m.size() <= kMaxMessage ? m : m.substr(0, kMaxMessage) + "...";
  }
  std::string field_;
};

/// Every setting against its allowed range (the algorithm one of Algorithms(), the budgets,
/// workers, population, extra objectives); throws InvalidSetting. Optimise calls it first.
void CheckSettings(const OptimiserSettings& settings);

/// NLopt's "cobyla", "bobyqa", "neldermead", "isres", "esch", "crs2", "direct", then the
/// population searches (PopulationAlgorithms()), then "ipopt" (tuner/ipopt_search.hpp).
const std::vector<std::string>& Algorithms();

/// The seed of evaluation index (1-based) of a run seeded with seed.
std::uint64_t EvaluationSeed(std::uint64_t seed, int index);
/// The 32 bits a search algorithm's own generator is seeded with: those of the mixed seed,
/// so that seeds equal modulo 2^32 still search differently.
std::uint32_t SearchSeed(std::uint64_t seed);

/// Runs the algorithm from problem.start() within its bounds. Throws InvalidSetting
/// (CheckSettings) or std::invalid_argument for a start outside the bounds, before any
/// evaluation; rethrows what an evaluation or a hook threw.
OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const OptimiseHooks& hooks);
/// The same with only a progress hook.
OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const std::function<void(const EvaluationRecord& latest,
                                                 const EvaluationRecord& best)>& progress = {});

}  // namespace kurmet::tuner
