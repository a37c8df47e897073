// An optimisation problem of the tuner: a pure function of a parameter vector and a seed,
// minimised within box bounds subject to inequality constraints (each satisfied when <= 0).
// A simulation that diverges or faults is a failed evaluation (ok false, its reason), never
// an exception out of Evaluate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace kurmet::tuner {

struct Evaluation {
  bool ok = false;                  // the evaluation ran to its end
  std::string failure;              // why not
  double objective = 0;             // minimised
  std::vector<double> constraints;  // one per constraint name, each satisfied when <= 0
  // What the problem measured besides (the jump's heights, ...), by name, for the report.
  std::vector<std::pair<std::string, double>> metrics;
  // A least-squares problem's weighted residuals (residual_count() of them); its objective is
  // then half their mean square. Empty for other problems.
  std::vector<double> residuals;
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::vector<std::string> parameter_names() const = 0;
  virtual std::vector<double> lower() const = 0;
  virtual std::vector<double> upper() const = 0;
  /// Where a local search starts (the baseline).
  virtual std::vector<double> start() const = 0;
  virtual std::vector<std::string> constraint_names() const = 0;
  /// The names of the metrics every evaluation that runs reports (Evaluation::metrics), which
  /// a multi-objective search may take as objectives; empty: not declared (not checked).
  virtual std::vector<std::string> metric_names() const { return {}; }
  /// The same x and seed give the same evaluation.
  virtual Evaluation Evaluate(const std::vector<double>& x, std::uint64_t seed) const = 0;
  /// A least-squares problem's number of residuals (0: not one): what lets Ipopt use the
  /// Gauss-Newton Hessian of their Jacobian.
  virtual std::size_t residual_count() const { return 0; }
  /// The step of a finite difference (Ipopt's derivatives), as a fraction of each
  /// parameter's bound range: above the noise the problem's evaluations carry.
  virtual double difference_step() const { return 1e-4; }
};

/// The largest constraint value, 0 if all are satisfied (a failed evaluation: +infinity).
double Violation(const Evaluation& e);

/// The metric by name: nullptr when the evaluation does not report it.
const double* FindMetric(const Evaluation& e, const std::string& name);
/// The same as a number, NaN when it is not reported.
double MetricValue(const Evaluation& e, const std::string& name);

}  // namespace kurmet::tuner
