#include "tuner/optimiser.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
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
  bool local;  // starts from problem.start() with steps of initial_step_fraction
};

const std::vector<Algorithm>& Table() {
  static const std::vector<Algorithm> table = {
      {"cobyla", nlopt::LN_COBYLA, true, true},
      {"bobyqa", nlopt::LN_BOBYQA, false, true},
      {"neldermead", nlopt::LN_NELDERMEAD, false, true},
      {"isres", nlopt::GN_ISRES, true, false},
      {"esch", nlopt::GN_ESCH, false, false},
      {"crs2", nlopt::GN_CRS2_LM, false, false},
      {"direct", nlopt::GN_DIRECT_L, false, false},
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

// Feasible: every constraint at or below 0, exactly (NLopt's own tolerance lets its iterates
// sit just outside an active constraint; such a point is not reported as satisfying it).
bool Better(const EvaluationRecord& a, const EvaluationRecord& b) {
  const double va = Violation(a.evaluation), vb = Violation(b.evaluation);
  const bool fa = va <= 0.0, fb = vb <= 0.0;
  if (fa != fb) return fa;
  if (fa) return a.evaluation.objective < b.evaluation.objective;
  return va < vb;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// A stop the run asked for itself (budget or cancel), as opposed to NLopt's own reasons.
struct StopRequest {
  std::string reason;
};

struct Run {
  const Problem& problem;
  const OptimiserSettings& settings;
  const Algorithm& algorithm;
  const OptimiseHooks& hooks;
  OptimiseResult result;
  double seconds_used = 0;  // evaluation time so far, recorded evaluations included
  // NLopt asks for the objective and then each constraint at the same x: one evaluation.
  std::vector<double> last_x;
  bool has_last = false;
  // An exception from the problem or the progress callback: NLopt's C core must not see it,
  // so it is kept, the search stopped, and it is thrown again once NLopt has returned.
  std::exception_ptr error;
  nlopt::opt* opt = nullptr;

  // f(), or fallback after keeping what it threw.
  std::string stop_reason;  // of a StopRequest

  template <class F>
  double Guarded(F f, double fallback) {
    if (error || !stop_reason.empty()) return fallback;
    try {
      return f();
    } catch (const StopRequest& stop) {
      stop_reason = stop.reason;
      opt->force_stop();
      return fallback;
    } catch (...) {
      error = std::current_exception();
      opt->force_stop();
      return fallback;
    }
  }

  // Runs the evaluation, or takes it from the record; throws StopRequest when the budget of
  // time is spent or the run is cancelled.
  EvaluationRecord Next(const std::vector<double>& x) {
    EvaluationRecord r;
    r.index = static_cast<int>(result.history.size()) + 1;
    r.x = x;
    r.seed = EvaluationSeed(settings.seed, r.index);
    if (static_cast<std::size_t>(r.index) <= hooks.recorded.size()) {
      const EvaluationRecord& old = hooks.recorded[static_cast<std::size_t>(r.index) - 1];
      if (old.index != r.index || old.seed != r.seed || !SameBits(old.x, x)) {
        throw std::runtime_error("recorded evaluation " + std::to_string(old.index) +
                                 " is not the one this run asks for (other settings, problem or "
                                 "configuration): it cannot be resumed");
      }
      r = old;
      r.replayed = true;
      return r;
    }
    if (settings.max_seconds > 0 && seconds_used >= settings.max_seconds) {
      throw StopRequest{"max time"};
    }
    if (!result.history.empty() && Violation(result.best.evaluation) <= 0.0 &&
        result.best.evaluation.objective <= settings.target_objective) {
      throw StopRequest{"target reached"};
    }
    if (settings.max_stall_evaluations > 0 && !result.history.empty() &&
        static_cast<int>(result.history.size()) - result.best.index >=
            settings.max_stall_evaluations) {
      throw StopRequest{"no improvement"};
    }
    if (hooks.cancelled && hooks.cancelled()) throw StopRequest{"cancelled"};
    const auto start = std::chrono::steady_clock::now();
    r.evaluation = problem.Evaluate(x, r.seed);
    r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }

  const Evaluation& At(const std::vector<double>& x) {
    if (has_last && x == last_x) return result.history.back().evaluation;
    EvaluationRecord r = Next(x);
    seconds_used += r.duration_s;
    if (r.evaluation.ok && r.evaluation.constraints.size() != problem.constraint_names().size()) {
      r.evaluation.ok = false;
      r.evaluation.failure = "the problem returned the wrong number of constraints";
    }
    bool finite = std::isfinite(r.evaluation.objective);
    for (double c : r.evaluation.constraints) finite = finite && std::isfinite(c);
    if (r.evaluation.ok && !finite) {
      r.evaluation.ok = false;
      r.evaluation.failure = "the objective or a constraint is not a finite number";
    }
    result.history.push_back(r);
    if (result.history.size() == 1 || Better(r, result.best)) {
      result.best = r;
    }
    last_x = x;
    has_last = true;
    if (hooks.progress) hooks.progress(result.history.back(), result.best);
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
  OptimiseHooks hooks;
  hooks.progress = progress;
  return Optimise(problem, settings, hooks);
}

OptimiseResult Optimise(const Problem& problem, const OptimiserSettings& settings,
                        const OptimiseHooks& hooks) {
  const auto found = std::find_if(Table().begin(), Table().end(),
                                  [&](const Algorithm& a) { return settings.algorithm == a.name; });
  if (found == Table().end()) {
    std::string names;
    for (const std::string& name : Algorithms()) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument("algorithm: " + settings.algorithm + " is not one of NLopt's " +
                                names);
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
  Run run{problem, settings, *found, hooks, {}, 0, {}, false, nullptr, nullptr, {}};
  nlopt::opt opt(found->id, static_cast<unsigned>(n));
  run.opt = &opt;
  // The global algorithms' own generator (NLopt's Mersenne twister) takes 32 bits: those of
  // the mixed seed, so that seeds equal modulo 2^32 still search differently.
  nlopt::srand(static_cast<unsigned long>(Mix(settings.seed) & 0xffffffffULL));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(settings.max_evaluations);
  if (found->local) {
    std::vector<double> step(n);
    for (std::size_t i = 0; i < n; ++i) step[i] = settings.initial_step_fraction * (hi[i] - lo[i]);
    opt.set_initial_step(step);
  }
  opt.set_min_objective(
      [](unsigned dimension, const double* px, double*, void* data) {
        Run& r = *static_cast<Run*>(data);
        return r.Guarded([&] { return r.Objective(std::vector<double>(px, px + dimension)); },
                         kFailedObjective);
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
            return c.run->Guarded(
                [&] {
                  const Evaluation& e = c.run->At(std::vector<double>(px, px + dimension));
                  return e.ok ? e.constraints[c.k] : 1.0;
                },
                1.0);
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
    run.result.stop_reason = run.stop_reason.empty() ? "stopped" : run.stop_reason;
  } catch (const std::runtime_error& e) {
    if (!run.error) run.result.stop_reason = std::string("NLopt failed: ") + e.what();
  } catch (const std::invalid_argument&) {
    if (!run.error) throw;
  }
  if (run.error) std::rethrow_exception(run.error);
  run.result.evaluations = static_cast<int>(run.result.history.size());
  run.result.feasible = run.result.evaluations > 0 && Violation(run.result.best.evaluation) <= 0.0;
  return run.result;
}

}  // namespace kurmet::tuner
