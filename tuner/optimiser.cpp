#include "tuner/optimiser.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kurmet::tuner {
namespace {

constexpr double kPenaltyWeight = 1e4;
constexpr double kFailedObjective = 1e6;  // above any objective of a run that completes

struct Algorithm {
  const char* name;
  nlopt::algorithm id;
  bool native_constraints;
};

const std::vector<Algorithm>& Table() {
  static const std::vector<Algorithm> table = {
      {"cobyla", nlopt::LN_COBYLA, true},
      {"bobyqa", nlopt::LN_BOBYQA, false},
      {"neldermead", nlopt::LN_NELDERMEAD, false},
      {"isres", nlopt::GN_ISRES, true},
      {"esch", nlopt::GN_ESCH, false},
      {"crs2", nlopt::GN_CRS2_LM, false},
      {"direct", nlopt::GN_DIRECT_L, false},
  };
  return table;
}

// SplitMix64: a seed per evaluation index, well spread whatever the run's seed.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

bool Better(const EvaluationRecord& a, const EvaluationRecord& b, double tolerance) {
  const double va = Violation(a.evaluation), vb = Violation(b.evaluation);
  const bool fa = va <= tolerance, fb = vb <= tolerance;
  if (fa != fb) return fa;
  if (fa) return a.evaluation.objective < b.evaluation.objective;
  return va < vb;
}

struct Run {
  const Problem& problem;
  const OptimiserSettings& settings;
  const Algorithm& algorithm;
  const std::function<void(const EvaluationRecord&, const EvaluationRecord&)>& progress;
  OptimiseResult result;
  // NLopt asks for the objective and then each constraint at the same x: one evaluation.
  std::vector<double> last_x;
  bool has_last = false;

  const Evaluation& At(const std::vector<double>& x) {
    if (has_last && x == last_x) return result.history.back().evaluation;
    EvaluationRecord r;
    r.index = static_cast<int>(result.history.size()) + 1;
    r.x = x;
    r.seed = EvaluationSeed(settings.seed, r.index);
    r.evaluation = problem.Evaluate(x, r.seed);
    if (r.evaluation.ok && r.evaluation.constraints.size() != problem.constraint_names().size()) {
      r.evaluation.ok = false;
      r.evaluation.failure = "the problem returned the wrong number of constraints";
    }
    result.history.push_back(r);
    if (result.history.size() == 1 || Better(r, result.best, settings.constraint_tolerance)) {
      result.best = r;
    }
    last_x = x;
    has_last = true;
    if (progress) progress(result.history.back(), result.best);
    return result.history.back().evaluation;
  }

  double Objective(const std::vector<double>& x) {
    const Evaluation& e = At(x);
    if (!e.ok) return kFailedObjective;
    if (algorithm.native_constraints) return e.objective;
    double positive = 0;
    for (double c : e.constraints) positive += std::max(0.0, c);
    return e.objective + kPenaltyWeight * positive * positive;
  }
};

}  // namespace

const std::vector<std::string>& Algorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Algorithm& a : Table()) n.emplace_back(a.name);
    return n;
  }();
  return names;
}

std::uint64_t EvaluationSeed(std::uint64_t seed, int index) {
  return Mix(Mix(seed) + static_cast<std::uint64_t>(index));
}

OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const std::function<void(const EvaluationRecord& latest,
                                                 const EvaluationRecord& best)>& progress) {
  const auto found = std::find_if(Table().begin(), Table().end(),
                                  [&](const Algorithm& a) { return settings.algorithm == a.name; });
  if (found == Table().end()) {
    throw std::invalid_argument("algorithm: " + settings.algorithm + " is not one of NLopt's " +
                                "cobyla, bobyqa, neldermead, isres, esch, crs2, direct");
  }
  const std::vector<double> lo = problem.lower(), hi = problem.upper();
  std::vector<double> x = problem.start();
  const std::size_t n = x.size();
  if (lo.size() != n || hi.size() != n) throw std::invalid_argument("bounds of the wrong size");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(x[i] >= lo[i] && x[i] <= hi[i])) {
      throw std::invalid_argument("start: " + problem.parameter_names()[i] +
                                  " is outside its bounds");
    }
  }
  Run run{problem, settings, *found, progress, {}, {}, false};
  nlopt::opt opt(found->id, static_cast<unsigned>(n));
  nlopt::srand(settings.seed);  // the global algorithms' own random numbers
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(settings.max_evaluations);
  if (settings.max_seconds > 0) opt.set_maxtime(settings.max_seconds);
  std::vector<double> step(n);
  for (std::size_t i = 0; i < n; ++i) step[i] = settings.initial_step_fraction * (hi[i] - lo[i]);
  if (found->id != nlopt::GN_ISRES && found->id != nlopt::GN_ESCH &&
      found->id != nlopt::GN_CRS2_LM && found->id != nlopt::GN_DIRECT_L) {
    opt.set_initial_step(step);
  }
  opt.set_min_objective(
      [](unsigned dimension, const double* px, double*, void* data) {
        return static_cast<Run*>(data)->Objective(std::vector<double>(px, px + dimension));
      },
      &run);
  struct Constraint {
    Run* run;
    std::size_t k;
  };
  std::vector<Constraint> constraints;  // NLopt keeps pointers to them: sized once
  if (found->native_constraints) {
    constraints.reserve(problem.constraint_names().size());
    for (std::size_t k = 0; k < problem.constraint_names().size(); ++k) {
      constraints.push_back({&run, k});
      opt.add_inequality_constraint(
          [](unsigned dimension, const double* px, double*, void* data) {
            const Constraint& c = *static_cast<const Constraint*>(data);
            const Evaluation& e = c.run->At(std::vector<double>(px, px + dimension));
            return e.ok ? e.constraints[c.k] : 1.0;
          },
          &constraints.back(), settings.constraint_tolerance);
    }
  }
  double value = 0;
  try {
    const nlopt::result r = opt.optimize(x, value);
    run.result.stop_reason = r == nlopt::MAXEVAL_REACHED   ? "max evaluations"
                             : r == nlopt::MAXTIME_REACHED ? "max time"
                                                           : "converged";
  } catch (const nlopt::roundoff_limited&) {
    run.result.stop_reason = "round-off limited";
  } catch (const nlopt::forced_stop&) {
    run.result.stop_reason = "stopped";
  } catch (const std::runtime_error& e) {
    run.result.stop_reason = std::string("NLopt failed: ") + e.what();
  }
  run.result.evaluations = static_cast<int>(run.result.history.size());
  run.result.feasible = run.result.evaluations > 0 &&
                        Violation(run.result.best.evaluation) <= settings.constraint_tolerance;
  return run.result;
}

}  // namespace kurmet::tuner
