#include "tuner/nlopt_search.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "tuner/run_book.hpp"

namespace kurmet::tuner {
namespace {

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

// COBYLA and BOBYQA rescale x by the initial steps and back, which can move the start by an
// ulp, and the hop and jump evaluations answer such a change. For the local algorithms a point
// within rounding of the start is the start, so their first evaluation is the start's own and
// their best is never worse than it.
std::vector<double> SnappedToStart(std::vector<double> x, const std::vector<double>& start) {
  constexpr double kRounding = 4 * std::numeric_limits<double>::epsilon();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(std::abs(x[i] - start[i]) <= kRounding * std::abs(start[i]))) return x;  // NaN too
  }
  return start;
}

struct Run {
  const Algorithm& algorithm;
  RunBook book;
  std::vector<double> start;
  // NLopt asks for the objective and then each constraint at the same x: one evaluation.
  std::vector<double> last_x;
  bool has_last = false;
  // An exception from the problem or a hook: NLopt's C core must not see it, so it is kept,
  // the search stopped, and it is thrown again once NLopt has returned.
  std::exception_ptr error;
  std::string stop_reason;  // of a StopRequest
  nlopt::opt* opt = nullptr;

  // f(), or fallback after keeping what it threw.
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

  const Evaluation& At(const std::vector<double>& asked) {
    const std::vector<double> x = algorithm.local ? SnappedToStart(asked, start) : asked;
    if (has_last && x == last_x) return book.result().history.back().evaluation;
    EvaluationRecord r = book.Begin(x);
    if (!r.replayed) {
      book.CheckBudget(1);
      book.Evaluate(r);
    }
    last_x = x;
    has_last = true;
    return book.Finish(std::move(r)).evaluation;
  }

  double Objective(const std::vector<double>& x) {
    const Evaluation& e = At(x);
    return algorithm.native_constraints ? (e.ok ? e.objective : kFailedObjective)
                                        : PenalisedObjective(e);
  }
};

}  // namespace

const std::vector<std::string>& NloptAlgorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Algorithm& a : Table()) n.emplace_back(a.name);
    return n;
  }();
  return names;
}

OptimiseResult OptimiseNlopt(const Problem& problem, const OptimiserSettings& settings,
                             const OptimiseHooks& hooks) {
  const Algorithm& found = *std::find_if(Table().begin(), Table().end(), [&](const Algorithm& a) {
    return settings.algorithm == a.name;
  });
  const std::vector<double> lo = problem.lower(), hi = problem.upper();
  std::vector<double> x = problem.start();
  const std::size_t n = x.size();
  Run run{found, RunBook(problem, settings, hooks), x, {}, false, nullptr, {}, nullptr};
  nlopt::opt opt(found.id, static_cast<unsigned>(n));
  run.opt = &opt;
  // The global algorithms' own generator (NLopt's Mersenne twister) takes 32 bits: those of
  // the mixed seed, so that seeds equal modulo 2^32 still search differently.
  nlopt::srand(SearchSeed(settings.seed));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(settings.max_evaluations);
  if (found.local) {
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
  if (found.native_constraints) {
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
  std::string reason;
  try {
    const nlopt::result r = opt.optimize(x, value);
    reason = r == nlopt::MAXEVAL_REACHED   ? "max evaluations"
             : r == nlopt::MAXTIME_REACHED ? "max time"
                                           : "converged";
  } catch (const nlopt::roundoff_limited&) {
    reason = "round-off limited";
  } catch (const nlopt::forced_stop&) {
    reason = run.stop_reason.empty() ? "stopped" : run.stop_reason;
  } catch (const std::runtime_error& e) {
    if (!run.error) reason = std::string("NLopt failed: ") + e.what();
  } catch (const std::invalid_argument&) {
    if (!run.error) throw;
  }
  if (run.error) std::rethrow_exception(run.error);
  return run.book.TakeResult(reason);
}

}  // namespace kurmet::tuner
