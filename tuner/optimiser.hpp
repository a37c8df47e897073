// One optimiser interface over NLopt's local (COBYLA, BOBYQA, Nelder-Mead) and global
// (ISRES, ESCH, CRS2, DIRECT) algorithms. COBYLA and ISRES take the constraints natively;
// the others see a penalised objective, objective + kPenaltyWeight x (sum of the positive
// constraint values)^2, and a failed evaluation as kFailedObjective. Evaluations run one at
// a time in NLopt's order; each gets the seed (settings.seed, index) derives, so a run is
// reproducible. The best evaluation is the feasible one (every constraint at or below 0,
// exactly) of least objective, else the one of least violation. A non-finite objective or
// constraint makes a failed evaluation; an exception from the problem or the progress
// callback stops the search and comes out of Optimise.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tuner/problem.hpp"

namespace kurmet::tuner {

struct OptimiserSettings {
  std::string algorithm = "cobyla";  // one of Algorithms()
  int max_evaluations = 200;
  double max_seconds = 0;  // 0: no wall-time limit
  std::uint64_t seed = 1;
  // A local algorithm's first steps: this fraction of each parameter's bound range.
  double initial_step_fraction = 0.1;
  double constraint_tolerance = 1e-6;  // NLopt's, for its iterates (not the report's)
};

struct EvaluationRecord {
  int index = 0;  // 1-based, in the order they ran
  std::vector<double> x;
  std::uint64_t seed = 0;
  Evaluation evaluation;
};

struct OptimiseResult {
  EvaluationRecord best;
  bool feasible = false;  // best satisfies every constraint
  int evaluations = 0;
  std::string stop_reason;  // NLopt's
  std::vector<EvaluationRecord> history;
};

/// "cobyla", "bobyqa", "neldermead", "isres", "esch", "crs2", "direct".
const std::vector<std::string>& Algorithms();

/// The seed of evaluation index (1-based) of a run seeded with seed.
std::uint64_t EvaluationSeed(std::uint64_t seed, int index);

/// Runs the algorithm from problem.start() within its bounds. progress (optional) is called
/// after each evaluation with it and the best so far. Throws std::invalid_argument for an
/// unknown algorithm, a start outside the bounds or no evaluation budget, before any
/// evaluation; rethrows what an evaluation or progress threw.
OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const std::function<void(const EvaluationRecord& latest,
                                                 const EvaluationRecord& best)>& progress = {});

}  // namespace kurmet::tuner
