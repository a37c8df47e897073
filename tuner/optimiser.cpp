#include "tuner/optimiser.hpp"

#include <algorithm>
#include <stdexcept>

#include "tuner/nlopt_search.hpp"
#include "tuner/population_search.hpp"

namespace kurmet::tuner {
namespace {

// SplitMix64: a seed per evaluation index, well spread whatever the run's seed.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

const std::vector<std::string>& Algorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = NloptAlgorithms();
    for (const std::string& a : PopulationAlgorithms()) n.push_back(a);
    return n;
  }();
  return names;
}

std::uint64_t EvaluationSeed(std::uint64_t seed, int index) {
  return Mix(Mix(seed) + static_cast<std::uint64_t>(index));
}

std::uint32_t SearchSeed(std::uint64_t seed) {
  return static_cast<std::uint32_t>(Mix(seed) & 0xffffffffULL);
}

OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const std::function<void(const EvaluationRecord& latest,
                                                 const EvaluationRecord& best)>& progress) {
  OptimiseHooks hooks;
  hooks.progress = progress;
  return Optimise(problem, settings, hooks);
}

OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const OptimiseHooks& hooks) {
  if (std::find(Algorithms().begin(), Algorithms().end(), settings.algorithm) ==
      Algorithms().end()) {
    std::string names;
    for (const std::string& name : Algorithms()) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument("algorithm: " + settings.algorithm + " is not one of " + names);
  }
  if (!(settings.max_seconds >= 0)) {
    throw std::invalid_argument("max_seconds: " + std::to_string(settings.max_seconds) +
                                " is below 0");
  }
  if (settings.max_stall_evaluations < 0) {
    throw std::invalid_argument(
        "max_stall_evaluations: " + std::to_string(settings.max_stall_evaluations) + " is below 0");
  }
  if (settings.max_evaluations < 1) {
    throw std::invalid_argument("max_evaluations: " + std::to_string(settings.max_evaluations) +
                                " is below 1");
  }
  if (settings.workers < 0) {
    throw std::invalid_argument("workers: " + std::to_string(settings.workers) + " is below 0");
  }
  const std::vector<double> lo = problem.lower(), hi = problem.upper();
  const std::vector<double> x = problem.start();
  const std::size_t n = x.size();
  if (lo.size() != n || hi.size() != n) throw std::invalid_argument("bounds of the wrong size");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(x[i] >= lo[i] && x[i] <= hi[i])) {
      throw std::invalid_argument("start: " + problem.parameter_names()[i] +
                                  " is outside its bounds");
    }
  }
  if (IsPopulationAlgorithm(settings.algorithm))
    return OptimisePopulation(problem, settings, hooks);
  return OptimiseNlopt(problem, settings, hooks);
}

}  // namespace kurmet::tuner
