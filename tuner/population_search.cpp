#include "tuner/population_search.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <memory>

#include "tuner/batch_evaluator.hpp"
#include "tuner/pareto_front.hpp"
#include "tuner/run_book.hpp"

namespace kurmet::tuner {
namespace {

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
        extra_objectives(s.extra_objectives),
        workers(ResolveWorkers(s.workers)),
        dimension(p.lower().size()),
        constraints(p.constraint_names().size()) {}

  // Evaluates the batch (replaying what the record holds) and returns pagmo's fitness
  // vectors: [objective, constraints...] for gaco, [objective, extra objectives...] each
  // penalised for nsga2, the penalised objective otherwise.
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
      std::vector<double> objectives;
      if (!extra_objectives.empty()) {
        // RunBook::Finish has failed an evaluation without every objective.
        if (ObjectiveVector(e, extra_objectives, &objectives)) {
          const double penalty = Penalty(e);
          for (const double f : objectives) out.push_back(f + penalty);
        } else {
          out.insert(out.end(), extra_objectives.size() + 1, kFailedObjective);
        }
      } else if (!native) {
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
  const std::vector<std::string> extra_objectives;  // nsga2's; empty: one objective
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
  pagmo::vector_double::size_type get_nobj() const { return 1 + shared->extra_objectives.size(); }
  pagmo::vector_double::size_type get_nic() const {
    return shared->native ? shared->constraints : 0;
  }
  // The batch evaluator parallelises; pagmo must not call the problem from its own threads.
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "kurmet tuner problem"; }
};

pagmo::algorithm MakeAlgorithm(const std::string& name, unsigned generations, unsigned seed,
                               unsigned population, std::size_t dimension) {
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
  if (name == "nsga2") {
    // Deb's operators (simulated binary crossover, polynomial mutation) with his usual
    // mutation rate, one parameter in dimension per child.
    pagmo::nsga2 a(generations, 0.95, 20., 1.0 / static_cast<double>(dimension), 20., seed);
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
  static const std::vector<std::string> names = {"gaco", "pso_gen", "sga", "de", "cmaes", "nsga2"};
  return names;
}

bool IsPopulationAlgorithm(const std::string& name) {
  const auto& names = PopulationAlgorithms();
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool IsMultiObjectiveAlgorithm(const std::string& name) {
  return name == "nsga2";
}

void CheckMultiObjectiveSettings(const OptimiserSettings& o) {
  const std::vector<std::string>& extra = o.extra_objectives;
  const std::string form =
      "a metric the problem reports, by name (minimised), or '-' and its name (maximised), "
      "e.g. peak_current_a, -smallest_joint_margin_rad";
  if (!IsMultiObjectiveAlgorithm(o.algorithm)) {
    if (!extra.empty()) {
      throw InvalidSetting("extra_objectives", o.algorithm +
                                                   " has one objective: only nsga2 takes "
                                                   "further objectives");
    }
    return;
  }
  if (extra.empty()) {
    throw InvalidSetting(
        "extra_objectives",
        "nsga2 needs at least one further objective besides the problem's: " + form);
  }
  if (extra.size() > kMaxExtraObjectives) {
    throw InvalidSetting("extra_objectives", std::to_string(extra.size()) +
                                                 " objectives; at most " +
                                                 std::to_string(kMaxExtraObjectives));
  }
  for (std::size_t k = 0; k < extra.size(); ++k) {
    if (!IsObjectiveName(extra[k])) {
      throw InvalidSetting("extra_objectives", "'" + extra[k].substr(0, 40) +
                                                   "' is not of the form: " + form +
                                                   " (letters, digits, '_' or '.', at most " +
                                                   std::to_string(kMaxMetricName) + ")");
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (ObjectiveMetric(extra[j]) == ObjectiveMetric(extra[k])) {
        throw InvalidSetting("extra_objectives",
                             "the metric " + ObjectiveMetric(extra[k]) + " is listed twice");
      }
    }
  }
  const int size = o.population > 0 ? o.population : kDefaultPopulation;
  if (size % 4 != 0) {
    throw InvalidSetting("population", std::to_string(size) +
                                           " is not a multiple of 4: nsga2's population must "
                                           "be one, and at least 5 (pagmo's rule)");
  }
  if (o.max_evaluations < size) {
    throw InvalidSetting("max_evaluations",
                         std::to_string(o.max_evaluations) + " is below nsga2's population, " +
                             std::to_string(size) + " (its generations are whole)");
  }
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
      population = MakeAlgorithm(settings.algorithm, generations, seed, static_cast<unsigned>(size),
                                 problem.lower().size())
                       .evolve(population);
    }
    reason =
        shared->book.result().history.size() >= static_cast<std::size_t>(size) * (generations + 1)
            ? "max evaluations"
            : "converged";
  } catch (const StopRequest& stop) {
    reason = stop.reason;
  }
  OptimiseResult result = shared->book.TakeResult(reason);
  if (!settings.extra_objectives.empty())
    result.pareto_front = ParetoFront(result.history, settings.extra_objectives);
  return result;
}

}  // namespace kurmet::tuner
