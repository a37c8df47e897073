// The optimiser's population searches, from pagmo2 (Debian libpagmo-dev): gaco (extended ant
// colony, the constraints natively), pso_gen (particle swarm), sga (simple genetic
// algorithm), de (differential evolution), cmaes and nsga2 (multi-objective: the problem's
// objective and settings.extra_objectives), each on a penalised objective (nsga2: every
// objective penalised) where it has no constraints of its own. gaco, pso_gen and nsga2 hand
// whole generations to the batch evaluator (settings.workers threads); sga, de and cmaes
// evaluate one at a time (pagmo 2.18 gives them no batch evaluation), their first
// population in one batch. The budget: one population of settings.population (default 24)
// and as many generations as max_evaluations leaves room for. nsga2's result has the
// Pareto front of the whole run (tuner/pareto_front.hpp). Internal to tuner/.
#pragma once

#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

inline constexpr int kDefaultPopulation = 24;

/// "gaco", "pso_gen", "sga", "de", "cmaes", "nsga2".
const std::vector<std::string>& PopulationAlgorithms();
bool IsPopulationAlgorithm(const std::string& name);
/// nsga2: the one that takes settings.extra_objectives (and needs one at least).
bool IsMultiObjectiveAlgorithm(const std::string& name);
/// CheckSettings' part for the extra objectives: at least one for nsga2, none for the
/// others; each a metric's name or '-' and one (IsObjectiveName), none twice, at most
/// kMaxExtraObjectives; nsga2's population a multiple of 4 (pagmo's rule: at least 5 and a
/// multiple of 4) and max_evaluations room for it. Throws InvalidSetting.
inline constexpr std::size_t kMaxExtraObjectives = 8;
void CheckMultiObjectiveSettings(const OptimiserSettings& settings);

/// settings checked by Optimise.
OptimiseResult OptimisePopulation(const Problem& problem, const OptimiserSettings& settings,
                                  const OptimiseHooks& hooks);

}  // namespace kurmet::tuner
