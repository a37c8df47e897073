// The optimiser interface against the problem solved by hand (tests/tuner/hand_solved.hpp).
#include "tuner/optimiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "tests/tuner/hand_solved.hpp"

namespace kurmet::tuner {
namespace {

using testing::HandSolved;

OptimiserSettings Settings(const char* algorithm, int max_evaluations) {
  OptimiserSettings s;
  s.algorithm = algorithm;
  s.max_evaluations = max_evaluations;
  return s;
}

TEST(Optimiser, CobylaFindsTheConstrainedMinimumByHand) {
  const OptimiserSettings s = Settings("cobyla", 400);
  const OptimiseResult r = Optimise(HandSolved{}, s);
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.best.x[0], 1.5, 1e-3);
  EXPECT_NEAR(r.best.x[1], 0.5, 1e-3);
  EXPECT_NEAR(r.best.evaluation.objective, 0.5, 1e-3);
  EXPECT_LE(r.evaluations, 400);
}

// The hop tuning's first two knobs: theta_defl in 0.05-0.45 rad from the shipped 0.267, and
// T_pr_td in 0.03-0.15 s from 0.118. COBYLA and BOBYQA rescale x by the initial steps and back,
// which turns 0.118 into 0.11800000000000001 at their first point; a hop sweep evaluated there
// differs from the start's.
class TwoKnobs final : public Problem {
 public:
  std::vector<std::string> parameter_names() const override { return {"defl", "t"}; }
  std::vector<double> lower() const override { return {0.05, 0.03}; }
  std::vector<double> upper() const override { return {0.45, 0.15}; }
  std::vector<double> start() const override { return {0.267, 0.118}; }
  std::vector<std::string> constraint_names() const override { return {"t - 0.14"}; }
  Evaluation Evaluate(const std::vector<double>& v, std::uint64_t) const override {
    Evaluation e;
    e.ok = true;
    e.objective = (v[0] - 0.2) * (v[0] - 0.2) + (v[1] - 0.1) * (v[1] - 0.1);
    e.constraints = {v[1] - 0.14};
    return e;
  }
};

// Their first evaluation is the start, bit for bit.
TEST(Optimiser, ALocalSearchsFirstEvaluationIsItsStartBitForBit) {
  for (const char* algorithm : {"cobyla", "bobyqa"}) {
    SCOPED_TRACE(algorithm);
    const OptimiserSettings s = Settings(algorithm, 5);
    const OptimiseResult r = Optimise(TwoKnobs{}, s);
    ASSERT_FALSE(r.history.empty());
    EXPECT_EQ(r.history[0].x, TwoKnobs{}.start());
  }
}

TEST(Optimiser, PenalisedAlgorithmsComeCloseAndNeverPickAFailedEvaluation) {
  for (const char* algorithm : {"bobyqa", "neldermead"}) {
    SCOPED_TRACE(algorithm);
    const OptimiserSettings s = Settings(algorithm, 800);
    // From (2.4, -0.5), 0.1 from the failing region: the first steps (0.6) reach into it.
    const OptimiseResult r = Optimise(HandSolved({2.4, -0.5}), s);
    int failed = 0;
    for (const EvaluationRecord& e : r.history) failed += e.evaluation.ok ? 0 : 1;
    EXPECT_GT(failed, 0) << "the search never met a failed evaluation";
    ASSERT_TRUE(r.best.evaluation.ok);
    // The penalty leaves the optimum a little outside the line (by about 1 / (2 x 1e4)).
    EXPECT_NEAR(r.best.x[0] + r.best.x[1], 2.0, 1e-3);
    EXPECT_NEAR(r.best.x[0], 1.5, 2e-2);
    EXPECT_NEAR(r.best.evaluation.objective, 0.5, 2e-2);
  }
}

TEST(Optimiser, AGlobalSearchIsReproducibleForItsSeed) {
  OptimiserSettings s;
  s.algorithm = "isres";
  s.max_evaluations = 300;
  s.seed = 7;
  const OptimiseResult a = Optimise(HandSolved{}, s);
  const OptimiseResult b = Optimise(HandSolved{}, s);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    ASSERT_EQ(a.history[i].x, b.history[i].x) << "evaluation " << i + 1;
    ASSERT_EQ(a.history[i].seed, b.history[i].seed);
  }
  // Each evaluation's seed is derived from the run's and its index: all different.
  EXPECT_NE(a.history[0].seed, a.history[1].seed);
  EXPECT_EQ(a.history[4].seed, EvaluationSeed(7, 5));
  s.seed = 8;
  EXPECT_NE(Optimise(HandSolved{}, s).history[1].x, a.history[1].x);
}

// A problem whose evaluation throws at its third call, as a bug in a problem would.
class Throwing final : public Problem {
 public:
  std::vector<std::string> parameter_names() const override { return {"x"}; }
  std::vector<double> lower() const override { return {-1}; }
  std::vector<double> upper() const override { return {1}; }
  std::vector<double> start() const override { return {0.5}; }
  std::vector<std::string> constraint_names() const override { return {"x"}; }
  Evaluation Evaluate(const std::vector<double>& v, std::uint64_t) const override {
    if (++calls_ == 3) throw std::logic_error("the problem's own bug");
    Evaluation e;
    e.ok = true;
    e.objective = v[0] * v[0];
    e.constraints = {calls_ == 2 ? std::nan("") : v[0]};
    return e;
  }
  mutable int calls_ = 0;
};

TEST(Optimiser, AnExceptionFromTheProblemComesOutAndANanConstraintIsAFailure) {
  for (const char* algorithm : {"cobyla", "bobyqa"}) {
    SCOPED_TRACE(algorithm);
    Throwing problem;
    OptimiserSettings s;
    s.algorithm = algorithm;
    std::vector<EvaluationRecord> seen;
    try {
      Optimise(problem, s, [&](const EvaluationRecord& latest, const EvaluationRecord&) {
        seen.push_back(latest);
      });
      FAIL() << "no exception";
    } catch (const std::logic_error& e) {
      EXPECT_STREQ(e.what(), "the problem's own bug");
    }
    ASSERT_EQ(seen.size(), 2u) << "the search stopped at the exception";
    EXPECT_TRUE(seen[0].evaluation.ok);
    EXPECT_FALSE(seen[1].evaluation.ok) << "a NaN constraint is not satisfied";
  }
}

TEST(Optimiser, AnUnknownAlgorithmIsAnErrorNamingTheChoices) {
  OptimiserSettings s;
  s.algorithm = "gradient-free-magic";
  try {
    Optimise(HandSolved{}, s);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("algorithm: gradient-free-magic"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cobyla"), std::string::npos);
  }
}

}  // namespace
}  // namespace kurmet::tuner
