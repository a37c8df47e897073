// The population searches (pagmo2) against the problem solved by hand: each comes near the
// constrained minimum (1.5, 0.5), objective 0.5, within its budget; a run is the same, bit
// for bit, on 1 and on 3 worker threads; and a run handed the first evaluations of an
// earlier one ends as that run, evaluating only the rest.
#include <gtest/gtest.h>

#include "tests/tuner/hand_solved.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {
namespace {

using testing::HandSolved;

OptimiserSettings Settings(const char* algorithm, int evaluations, int workers) {
  OptimiserSettings s;
  s.algorithm = algorithm;
  s.max_evaluations = evaluations;
  s.workers = workers;
  s.seed = 11;
  return s;
}

TEST(PopulationSearch, EachAlgorithmComesNearTheMinimumByHandWithinItsBudget) {
  for (const char* algorithm : {"gaco", "pso_gen", "sga", "de", "cmaes"}) {
    SCOPED_TRACE(algorithm);
    const HandSolved problem;
    const OptimiseResult r = Optimise(problem, Settings(algorithm, 2400, 2));
    EXPECT_LE(r.evaluations, 2400);
    EXPECT_EQ(r.evaluations, problem.evaluated.load());
    ASSERT_TRUE(r.best.evaluation.ok);
    if (std::string(algorithm) == "gaco") {
      // gaco keeps the constraint itself: its best is feasible.
      EXPECT_TRUE(r.feasible);
    }
    // The penalised ones may sit up to 1 / (2 x 1e4) outside the line x + y = 2.
    EXPECT_LE(r.best.evaluation.constraints[0], 1e-4);
    EXPECT_NEAR(r.best.evaluation.objective, 0.5, 0.03);
    EXPECT_NEAR(r.best.x[0], 1.5, 0.15);
  }
}

TEST(PopulationSearch, ARunIsTheSameOnOneAndOnThreeWorkers) {
  for (const char* algorithm : {"gaco", "pso_gen", "de"}) {
    SCOPED_TRACE(algorithm);
    const OptimiseResult one = Optimise(HandSolved{}, Settings(algorithm, 240, 1));
    const OptimiseResult three = Optimise(HandSolved{}, Settings(algorithm, 240, 3));
    ASSERT_EQ(one.history.size(), three.history.size());
    for (std::size_t i = 0; i < one.history.size(); ++i) {
      ASSERT_EQ(one.history[i].x, three.history[i].x) << "evaluation " << i + 1;
      ASSERT_EQ(one.history[i].seed, three.history[i].seed);
    }
    EXPECT_EQ(one.best.index, three.best.index);
  }
}

TEST(PopulationSearch, ARunHandedItsFirstEvaluationsEndsAsTheWholeRun) {
  const OptimiseResult whole = Optimise(HandSolved{}, Settings("gaco", 240, 2));
  OptimiseHooks hooks;
  // 50: the first population (24) and part of the next generation's batch.
  hooks.recorded.assign(whole.history.begin(), whole.history.begin() + 50);
  const HandSolved problem;
  const OptimiseResult resumed = Optimise(problem, Settings("gaco", 240, 2), hooks);
  ASSERT_EQ(resumed.history.size(), whole.history.size());
  for (std::size_t i = 0; i < whole.history.size(); ++i) {
    ASSERT_EQ(resumed.history[i].x, whole.history[i].x) << "evaluation " << i + 1;
  }
  EXPECT_EQ(problem.evaluated.load(), whole.evaluations - 50);
}

}  // namespace
}  // namespace kurmet::tuner
