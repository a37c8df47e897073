// Resuming a run from its recorded evaluations, and the budgets that stop a run early,
// against the problem solved by hand. The reference is the same run made whole: a resumed
// run must ask for the very same points and end on the very same best, while evaluating
// only what the record did not hold.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tests/tuner/hand_solved.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {
namespace {

using testing::HandSolved;

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void ExpectSameRun(const OptimiseResult& a, const OptimiseResult& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    ASSERT_EQ(a.history[i].x, b.history[i].x) << "evaluation " << i + 1;
    ASSERT_TRUE(SameBits(a.history[i].evaluation.objective, b.history[i].evaluation.objective));
  }
  EXPECT_EQ(a.best.index, b.best.index);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

TEST(OptimiserResume, ARunHandedItsFirstEvaluationsEndsAsTheWholeRunAndEvaluatesOnlyTheRest) {
  for (const char* algorithm : {"cobyla", "isres", "neldermead"}) {
    SCOPED_TRACE(algorithm);
    OptimiserSettings s;
    s.algorithm = algorithm;
    s.max_evaluations = 120;
    s.seed = 3;
    const HandSolved whole_problem;
    const OptimiseResult whole = Optimise(whole_problem, s);
    ASSERT_EQ(whole.evaluations, whole_problem.evaluated.load());
    ASSERT_GT(whole.evaluations, 60);

    OptimiseHooks hooks;
    hooks.recorded.assign(whole.history.begin(), whole.history.begin() + 45);
    int replayed = 0;
    hooks.progress = [&](const EvaluationRecord& latest, const EvaluationRecord&) {
      replayed += latest.replayed ? 1 : 0;
    };
    const HandSolved resumed_problem;
    const OptimiseResult resumed = Optimise(resumed_problem, s, hooks);
    ExpectSameRun(whole, resumed);
    EXPECT_EQ(replayed, 45);
    EXPECT_EQ(resumed_problem.evaluated.load(), whole.evaluations - 45);
  }
}

TEST(OptimiserResume, ARecordOfOtherSettingsIsRefusedNotReplayed) {
  OptimiserSettings s;
  s.algorithm = "isres";
  s.max_evaluations = 50;
  s.seed = 3;
  const OptimiseResult first = Optimise(HandSolved{}, s);
  OptimiseHooks hooks;
  hooks.recorded = first.history;
  s.seed = 4;  // another seed asks for other points (and derives other evaluation seeds)
  const HandSolved problem;
  EXPECT_THROW(Optimise(problem, s, hooks), std::runtime_error);
  EXPECT_EQ(problem.evaluated.load(), 0);
}

TEST(OptimiserResume, CancelStopsBeforeTheNextEvaluation) {
  OptimiserSettings s;
  s.algorithm = "cobyla";
  s.max_evaluations = 200;
  OptimiseHooks hooks;
  int seen = 0;
  hooks.progress = [&](const EvaluationRecord&, const EvaluationRecord&) { ++seen; };
  hooks.cancelled = [&] { return seen >= 7; };
  const HandSolved problem;
  const OptimiseResult r = Optimise(problem, s, hooks);
  EXPECT_EQ(r.stop_reason, "cancelled");
  EXPECT_EQ(r.evaluations, 7);
  EXPECT_EQ(problem.evaluated.load(), 7);
}

TEST(OptimiserResume, TheTargetAndTheStallBudgetsStopTheRun) {
  OptimiserSettings s;
  s.algorithm = "cobyla";
  s.max_evaluations = 400;
  // The optimum's objective is 0.5 (by hand): a target of 0.6 is met on the way there.
  s.target_objective = 0.6;
  const OptimiseResult target = Optimise(HandSolved{}, s);
  EXPECT_EQ(target.stop_reason, "target reached");
  EXPECT_TRUE(target.feasible);
  EXPECT_LE(target.best.evaluation.objective, 0.6);
  EXPECT_GT(target.best.evaluation.objective, 0.5 - 1e-9);
  EXPECT_EQ(target.best.index, target.evaluations);  // it stops at once after

  s.target_objective = std::nan("");
  s.max_stall_evaluations = 5;
  const OptimiseResult stall = Optimise(HandSolved{}, s);
  EXPECT_EQ(stall.stop_reason, "no improvement");
  EXPECT_EQ(stall.evaluations - stall.best.index, 5);
}

TEST(OptimiserResume, TheTimeBudgetCountsTheRecordedEvaluations) {
  OptimiserSettings s;
  s.algorithm = "cobyla";
  s.max_evaluations = 200;
  const OptimiseResult first = Optimise(HandSolved{}, s);
  OptimiseHooks hooks;
  hooks.recorded.assign(first.history.begin(), first.history.begin() + 10);
  for (EvaluationRecord& r : hooks.recorded) r.duration_s = 1.0;  // as if each took 1 s
  s.max_seconds = 10;                                             // all spent by the record
  const HandSolved problem;
  const OptimiseResult resumed = Optimise(problem, s, hooks);
  EXPECT_EQ(resumed.stop_reason, "max time");
  EXPECT_EQ(resumed.evaluations, 10);
  EXPECT_EQ(problem.evaluated.load(), 0);
}

}  // namespace
}  // namespace kurmet::tuner
