// The optimiser's population searches, from pagmo2 (Debian libpagmo-dev): gaco (extended ant
// colony, the constraints natively), pso_gen (particle swarm), sga (simple genetic
// algorithm), de (differential evolution) and cmaes, each on a penalised objective where
// it has no constraints of its own. gaco and pso_gen hand whole generations to the batch
// evaluator (settings.workers threads); sga, de and cmaes evaluate one at a time (pagmo
// 2.18 gives them no batch evaluation), their first population in one batch. The budget:
// one population of settings.population (default 24) and as many generations as
// max_evaluations leaves room for. Internal to tuner/.
#pragma once

#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

/// "gaco", "pso_gen", "sga", "de", "cmaes".
const std::vector<std::string>& PopulationAlgorithms();
bool IsPopulationAlgorithm(const std::string& name);

/// settings checked by Optimise.
OptimiseResult OptimisePopulation(const Problem& problem, const OptimiserSettings& settings,
                                  const OptimiseHooks& hooks);

}  // namespace kurmet::tuner
