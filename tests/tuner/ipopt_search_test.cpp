// Ipopt through the optimiser interface, against problems solved by hand: a bounded curve
// fit whose parameters made the data (least squares, the Gauss-Newton Hessian), the hand
// solved constrained problem (quasi-Newton, the constraint native), and the residuals'
// Jacobian at the best point against its analytic form. A resumed run replays its record.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tests/tuner/hand_solved.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {
namespace {

// y(t) = a exp(-b t) + c sampled at t = 0, 0.1, ..., 3 from a = 2, b = 1.5, c = 0.3: the
// residuals (model - data) / sigma vanish there, and nowhere else within the bounds.
class ExponentialFit final : public Problem {
 public:
  static constexpr double kA = 2.0, kB = 1.5, kC = 0.3, kSigma = 0.01;
  static constexpr int kSamples = 31;

  std::vector<std::string> parameter_names() const override { return {"a", "b", "c"}; }
  std::vector<double> lower() const override { return {0.1, 0.1, -1}; }
  std::vector<double> upper() const override { return {10, 10, 1}; }
  std::vector<double> start() const override { return {1, 0.5, 0}; }
  std::vector<std::string> constraint_names() const override { return {}; }
  std::size_t residual_count() const override { return kSamples; }
  Evaluation Evaluate(const std::vector<double>& p, std::uint64_t) const override {
    ++evaluated;
    Evaluation e;
    e.ok = true;
    double sum = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double t = 0.1 * i;
      const double r = (Model(p[0], p[1], p[2], t) - Model(kA, kB, kC, t)) / kSigma;
      e.residuals.push_back(r);
      sum += r * r;
    }
    e.objective = 0.5 * sum / kSamples;
    return e;
  }
  static double Model(double a, double b, double c, double t) { return a * std::exp(-b * t) + c; }

  mutable std::atomic<int> evaluated{0};
};

OptimiserSettings IpoptSettings() {
  OptimiserSettings s;
  s.algorithm = "ipopt";
  s.max_evaluations = 400;
  return s;
}

TEST(IpoptSearch, FitsTheCurveToTheParametersThatMadeIt) {
  const ExponentialFit problem;
  const OptimiseResult r = Optimise(problem, IpoptSettings());
  EXPECT_EQ(r.stop_reason.rfind("converged", 0), 0u) << r.stop_reason;
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.best.x[0], ExponentialFit::kA, 1e-5);
  EXPECT_NEAR(r.best.x[1], ExponentialFit::kB, 1e-5);
  EXPECT_NEAR(r.best.x[2], ExponentialFit::kC, 1e-5);
  EXPECT_LT(r.best.evaluation.objective, 1e-8);
  // Gauss-Newton on a zero-residual fit converges in few iterations of 4 evaluations each.
  EXPECT_LT(r.evaluations, 150);
  EXPECT_EQ(r.evaluations, problem.evaluated.load());
}

TEST(IpoptSearch, ReturnsTheResidualsJacobianAtTheBestInTheParametersUnits) {
  const ExponentialFit problem;
  const OptimiseResult r = Optimise(problem, IpoptSettings());
  ASSERT_EQ(r.residual_jacobian.size(), 3u);
  const double a = r.best.x[0], b = r.best.x[1];
  for (int i = 0; i < ExponentialFit::kSamples; ++i) {
    const double t = 0.1 * i, s = ExponentialFit::kSigma;
    // d r / d a = exp(-b t) / sigma, d r / d b = -a t exp(-b t) / sigma, d r / d c = 1 / sigma;
    // forward steps of 1e-4 of the bound ranges (the default difference_step) leave an error of
    // half the step times the second derivative.
    ASSERT_EQ(r.residual_jacobian[0].size(), std::size_t{ExponentialFit::kSamples});
    EXPECT_NEAR(r.residual_jacobian[0][i], std::exp(-b * t) / s, 1e-9 / s);
    EXPECT_NEAR(r.residual_jacobian[1][i], -a * t * std::exp(-b * t) / s, 0.01 / s);
    EXPECT_NEAR(r.residual_jacobian[2][i], 1 / s, 1e-6 / s);
  }
}

TEST(IpoptSearch, TakesTheConstraintNativelyToTheHandSolution) {
  const testing::HandSolved problem;
  const OptimiseResult r = Optimise(problem, IpoptSettings());
  EXPECT_NEAR(r.best.x[0], 1.5, 1e-4);
  EXPECT_NEAR(r.best.x[1], 0.5, 1e-4);
  EXPECT_NEAR(r.best.evaluation.objective, 0.5, 1e-4);
  EXPECT_LE(r.best.evaluation.constraints[0], 1e-6);
  EXPECT_TRUE(r.residual_jacobian.empty());  // not a least-squares problem
}

TEST(IpoptSearch, StepsBackFromFailedEvaluations) {
  // From (2.45, -2.9) the first steps toward (1.5, 0.5) cross x = 2.5 where evaluations fail
  // only if Ipopt goes up in x; the differences near the start need the backward side.
  const testing::HandSolved problem({2.4999, -2.9});
  const OptimiseResult r = Optimise(problem, IpoptSettings());
  EXPECT_NEAR(r.best.x[0], 1.5, 1e-4);
  EXPECT_NEAR(r.best.x[1], 0.5, 1e-4);
}

TEST(IpoptSearch, IsTheSameOnOneWorkerAndOnTwo) {
  OptimiserSettings s = IpoptSettings();
  const ExponentialFit p1, p2;
  s.workers = 1;
  const OptimiseResult one = Optimise(p1, s);
  s.workers = 2;
  const OptimiseResult two = Optimise(p2, s);
  ASSERT_EQ(one.history.size(), two.history.size());
  for (std::size_t i = 0; i < one.history.size(); ++i) {
    ASSERT_EQ(one.history[i].x, two.history[i].x) << "evaluation " << i + 1;
    ASSERT_EQ(std::memcmp(&one.history[i].evaluation.objective,
                          &two.history[i].evaluation.objective, sizeof(double)),
              0);
  }
}

TEST(IpoptSearch, AResumedRunReplaysItsRecordAndEndsAsTheWholeRun) {
  const ExponentialFit whole_problem;
  const OptimiseResult whole = Optimise(whole_problem, IpoptSettings());
  ASSERT_GT(whole.evaluations, 20);
  OptimiseHooks hooks;
  hooks.recorded.assign(whole.history.begin(), whole.history.begin() + 17);  // mid-batch
  const ExponentialFit resumed_problem;
  const OptimiseResult resumed = Optimise(resumed_problem, IpoptSettings(), hooks);
  ASSERT_EQ(resumed.history.size(), whole.history.size());
  for (std::size_t i = 0; i < whole.history.size(); ++i)
    ASSERT_EQ(resumed.history[i].x, whole.history[i].x) << "evaluation " << i + 1;
  EXPECT_EQ(resumed.best.index, whole.best.index);
  EXPECT_EQ(resumed_problem.evaluated.load(), whole.evaluations - 17);
}

TEST(IpoptSearch, StopsAtItsEvaluationBudget) {
  OptimiserSettings s = IpoptSettings();
  s.max_evaluations = 10;
  const ExponentialFit problem;
  const OptimiseResult r = Optimise(problem, s);
  EXPECT_EQ(r.stop_reason, "max evaluations");
  EXPECT_LE(r.evaluations, 10);
  EXPECT_EQ(r.evaluations, problem.evaluated.load());
}

}  // namespace
}  // namespace kurmet::tuner
