#include "tuner/population_search.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <memory>

#include "tuner/batch_evaluator.hpp"
#include "tuner/run_book.hpp"

namespace kurmet::tuner {
namespace {

constexpr int kDefaultPopulation = 24;
constexpr unsigned kGacoMaxKernel = 63;  // pagmo's default solution archive

bool NativeConstraints(const std::string& algorithm) {
  return algorithm == "gaco";
}

// What every copy of the pagmo problem shares: the run's bookkeeping and the workers.
struct Shared {
  Shared(const Problem& p, const OptimiserSettings& s, const OptimiseHooks& h)
      : problem(p),
        book(p, s, h),
        native(NativeConstraints(s.algorithm)),
        workers(ResolveWorkers(s.workers)),
        dimension(p.lower().size()),
        constraints(p.constraint_names().size()) {}

  // Evaluates the batch (replaying what the record holds) and returns pagmo's fitness
  // vectors: [objective, constraints...] for gaco, the penalised objective otherwise.
  pagmo::vector_double Batch(const pagmo::vector_double& xs) {
    const std::size_t count = xs.size() / dimension;
    std::vector<std::vector<double>> points;
    points.reserve(count);
    for (std::size_t k = 0; k < count; ++k) {
      const auto first = xs.begin() + static_cast<std::ptrdiff_t>(k * dimension);
      points.emplace_back(first, first + static_cast<std::ptrdiff_t>(dimension));
    }
    pagmo::vector_double out;
    for (const EvaluationRecord* r : book.RunBatch(points, workers)) {
      const Evaluation& e = r->evaluation;
      if (!native) {
        out.push_back(PenalisedObjective(e));
      } else if (e.ok) {
        out.push_back(e.objective);
        out.insert(out.end(), e.constraints.begin(), e.constraints.end());
      } else {
        out.push_back(kFailedObjective);
        out.insert(out.end(), constraints, 1.0);  // every constraint violated
      }
    }
    return out;
  }

  const Problem& problem;
  RunBook book;
  const bool native;
  const int workers;
  const std::size_t dimension;
  const std::size_t constraints;
};

// The pagmo problem (a UDP): pagmo copies it, every copy shares one Shared.
struct PagmoProblem {
  std::shared_ptr<Shared> shared;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return shared->Batch(x); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& xs) const {
    return shared->Batch(xs);
  }
  bool has_batch_fitness() const { return true; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {shared->problem.lower(), shared->problem.upper()};
  }
  pagmo::vector_double::size_type get_nic() const {
    return shared->native ? shared->constraints : 0;
  }
  // The batch evaluator parallelises; pagmo must not call the problem from its own threads.
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "kurmet tuner problem"; }
};

pagmo::algorithm MakeAlgorithm(const std::string& name, unsigned generations, unsigned seed,
                               unsigned population) {
  if (name == "gaco") {
    pagmo::gaco a(generations, std::min(kGacoMaxKernel, population), 1.0, 0., 0.01, 1u, 7u, 100000u,
                  100000u, 0., false, seed);
    a.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(a);
  }
  if (name == "pso_gen") {
    pagmo::pso_gen a(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed);
    a.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(a);
  }
  if (name == "sga") {
    // Simulated binary crossover and polynomial mutation (the real-coded operators of
    // NSGA-II); pagmo's default exponential crossover barely moves on continuous problems.
    return pagmo::algorithm(
        pagmo::sga(generations, .90, 10., 0.1, 20., 2u, "sbx", "polynomial", "tournament", seed));
  }
  if (name == "de") return pagmo::algorithm(pagmo::de(generations, 0.8, 0.9, 2u, 1e-6, 1e-6, seed));
  // cmaes, kept inside the bounds.
  return pagmo::algorithm(
      pagmo::cmaes(generations, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true, seed));
}

}  // namespace

const std::vector<std::string>& PopulationAlgorithms() {
  static const std::vector<std::string> names = {"gaco", "pso_gen", "sga", "de", "cmaes"};
  return names;
}

bool IsPopulationAlgorithm(const std::string& name) {
  const auto& names = PopulationAlgorithms();
  return std::find(names.begin(), names.end(), name) != names.end();
}

OptimiseResult OptimisePopulation(const Problem& problem, const OptimiserSettings& settings,
                                  const OptimiseHooks& hooks) {
  const int size = std::min(settings.max_evaluations,
                            settings.population > 0 ? settings.population : kDefaultPopulation);
  // cmaes and de need 5 individuals at least; pagmo says so if there are fewer.
  const auto generations = static_cast<unsigned>((settings.max_evaluations - size) / size);
  auto shared = std::make_shared<Shared>(problem, settings, hooks);
  std::string reason;
  try {
    const pagmo::problem p{PagmoProblem{shared}};
    const unsigned seed = SearchSeed(settings.seed);
    // The first population is one batch, whatever the algorithm.
    pagmo::population population(p, pagmo::bfe(pagmo::member_bfe{}),
                                 static_cast<pagmo::population::size_type>(size), seed);
    if (generations > 0) {
      population = MakeAlgorithm(settings.algorithm, generations, seed, static_cast<unsigned>(size))
                       .evolve(population);
    }
    reason =
        shared->book.result().history.size() >= static_cast<std::size_t>(size) * (generations + 1)
            ? "max evaluations"
            : "converged";
  } catch (const StopRequest& stop) {
    reason = stop.reason;
  }
  return shared->book.TakeResult(reason);
}

}  // namespace kurmet::tuner
