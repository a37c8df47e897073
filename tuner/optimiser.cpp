#include "tuner/optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tuner/ipopt_search.hpp"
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

constexpr int kMaxEvaluations = 1000000;
constexpr double kMaxSeconds = 7 * 24 * 3600.0;
constexpr int kMaxWorkers = 256;
constexpr int kMinPopulation = 5;  // what de and cmaes need
constexpr int kMaxPopulation = 10000;

std::string Range(const std::string& value, const std::string& lo, const std::string& hi,
                  const std::string& zero_means = {}) {
  return value + " is outside the allowed range [" + lo + ", " + hi + "]" +
         (zero_means.empty() ? "" : " (0: " + zero_means + ")");
}

}  // namespace

void CheckSettings(const OptimiserSettings& o) {
  if (std::find(Algorithms().begin(), Algorithms().end(), o.algorithm) == Algorithms().end()) {
    std::string names;
    for (const std::string& name : Algorithms()) names += (names.empty() ? "" : ", ") + name;
    throw InvalidSetting("algorithm", o.algorithm.substr(0, 40) + " is not one of " + names);
  }
  const std::string max_evaluations = std::to_string(kMaxEvaluations);
  if (o.max_evaluations < 1 || o.max_evaluations > kMaxEvaluations) {
    throw InvalidSetting("max_evaluations",
                         Range(std::to_string(o.max_evaluations), "1", max_evaluations));
  }
  if (IsPopulationAlgorithm(o.algorithm) && o.max_evaluations < kMinPopulation) {
    throw InvalidSetting("max_evaluations", std::to_string(o.max_evaluations) +
                                                " is below a population search's smallest "
                                                "population, " +
                                                std::to_string(kMinPopulation));
  }
  if (!(o.max_seconds >= 0 && o.max_seconds <= kMaxSeconds)) {
    throw InvalidSetting("max_seconds", Range(std::to_string(o.max_seconds), "0",
                                              std::to_string(kMaxSeconds), "no limit"));
  }
  if (o.max_stall_evaluations < 0 || o.max_stall_evaluations > kMaxEvaluations) {
    throw InvalidSetting("max_stall_evaluations", Range(std::to_string(o.max_stall_evaluations),
                                                        "0", max_evaluations, "no limit"));
  }
  if (!(o.evaluation_timeout_s >= 0 && o.evaluation_timeout_s <= kMaxSeconds)) {
    throw InvalidSetting("evaluation_timeout_s", Range(std::to_string(o.evaluation_timeout_s), "0",
                                                       std::to_string(kMaxSeconds), "no limit"));
  }
  if (o.workers < 0 || o.workers > kMaxWorkers) {
    throw InvalidSetting("workers", Range(std::to_string(o.workers), "0",
                                          std::to_string(kMaxWorkers), "every core"));
  }
  if (o.population != 0 && (o.population < kMinPopulation || o.population > kMaxPopulation)) {
    throw InvalidSetting("population",
                         Range(std::to_string(o.population), std::to_string(kMinPopulation),
                               std::to_string(kMaxPopulation), "the default"));
  }
  if (std::isinf(o.target_objective)) {
    throw InvalidSetting("target_objective", "must be a finite number (or unset)");
  }
  CheckMultiObjectiveSettings(o);
}

const std::vector<std::string>& Algorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = NloptAlgorithms();
    for (const std::string& a : PopulationAlgorithms()) n.push_back(a);
    n.emplace_back("ipopt");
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
  CheckSettings(settings);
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
  if (IsIpoptAlgorithm(settings.algorithm)) return OptimiseIpopt(problem, settings, hooks);
  return OptimiseNlopt(problem, settings, hooks);
}

}  // namespace kurmet::tuner
