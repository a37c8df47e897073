// The optimiser's NLopt backend (tuner/optimiser.hpp): COBYLA, BOBYQA, Nelder-Mead, ISRES,
// ESCH, CRS2, DIRECT, one evaluation at a time in NLopt's order. Internal to tuner/.
#pragma once

#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

const std::vector<std::string>& NloptAlgorithms();
/// settings checked by Optimise.
OptimiseResult OptimiseNlopt(const Problem& problem, const OptimiserSettings& settings,
                             const OptimiseHooks& hooks);

}  // namespace kurmet::tuner
