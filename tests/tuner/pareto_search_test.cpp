// The multi-objective search (nsga2) and its Pareto front. On ZDT1 (Zitzler, Deb and Thiele
// 2000), whose front is known in closed form, the front found lies on it and spans it; a
// constraint cuts part of it off; the front of a history made by hand is the one worked
// out by hand; a run is the same on 1 and 2 workers and when resumed from its record; and
// the settings that cannot work are refused naming the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tests/tuner/hand_solved.hpp"
#include "tuner/optimiser.hpp"
#include "tuner/pareto_front.hpp"

namespace kurmet::tuner {
namespace {

// ZDT1 with n variables in [0, 1]: f1 = x1 (the objective), f2 = g (1 - sqrt(f1 / g)) (the
// metric "f2"), g = 1 + 9 (x2 + ... + xn) / (n - 1). Its front is x2 = ... = xn = 0, g = 1:
// f2 = 1 - sqrt(f1), f1 in [0, 1]. With min_f1 > 0, the constraint min_f1 - x1 <= 0 cuts
// off the part of the front below it.
class Zdt1 final : public Problem {
 public:
  explicit Zdt1(int n, double min_f1 = 0) : n_(n), min_f1_(min_f1) {}
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> names;
    for (int i = 1; i <= n_; ++i) names.push_back(std::string(1, 'x').append(std::to_string(i)));
    return names;
  }
  std::vector<double> lower() const override { return std::vector<double>(n_, 0.0); }
  std::vector<double> upper() const override { return std::vector<double>(n_, 1.0); }
  std::vector<double> start() const override { return std::vector<double>(n_, 0.5); }
  std::vector<std::string> constraint_names() const override {
    if (min_f1_ > 0) return {"min_f1 - x1"};
    return {};
  }
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t) const override {
    ++evaluated;
    double sum = 0;
    for (int i = 1; i < n_; ++i) sum += x[static_cast<std::size_t>(i)];
    const double g = 1 + 9 * sum / (n_ - 1);
    Evaluation e;
    e.ok = true;
    e.objective = x[0];
    if (min_f1_ > 0) e.constraints = {min_f1_ - x[0]};
    e.metrics = {{"g", g}, {"f2", g * (1 - std::sqrt(x[0] / g))}};
    return e;
  }

  mutable std::atomic<int> evaluated{0};

 private:
  int n_;
  double min_f1_;
};

OptimiserSettings Nsga2Settings(int evaluations, int workers) {
  OptimiserSettings s;
  s.algorithm = "nsga2";
  s.extra_objectives = {"f2"};
  s.population = 40;
  s.max_evaluations = evaluations;
  s.workers = workers;
  s.seed = 5;
  return s;
}

double Metric(const Evaluation& e, const std::string& name) {
  for (const auto& [n, v] : e.metrics) {
    if (n == name) return v;
  }
  return std::nan("");
}

const EvaluationRecord& Record(const OptimiseResult& r, int index) {
  return r.history.at(static_cast<std::size_t>(index - 1));
}

bool BitsEqual(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The whole run, bit for bit: every x, objective and metric, the best, the front.
void ExpectSameParetoRun(const OptimiseResult& a, const OptimiseResult& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    const EvaluationRecord &ra = a.history[i], &rb = b.history[i];
    ASSERT_EQ(ra.x.size(), rb.x.size());
    for (std::size_t k = 0; k < ra.x.size(); ++k)
      ASSERT_TRUE(BitsEqual(ra.x[k], rb.x[k])) << "evaluation " << i + 1;
    ASSERT_EQ(ra.seed, rb.seed);
    ASSERT_TRUE(BitsEqual(ra.evaluation.objective, rb.evaluation.objective));
    ASSERT_TRUE(BitsEqual(Metric(ra.evaluation, "f2"), Metric(rb.evaluation, "f2")));
  }
  EXPECT_EQ(a.best.index, b.best.index);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  EXPECT_EQ(a.pareto_front, b.pareto_front);
}

TEST(ParetoSearch, Nsga2FindsZdt1sFrontAndSpansIt) {
  for (const int n : {3, 5}) {
    SCOPED_TRACE(n);
    const Zdt1 problem(n);
    const OptimiseResult r = Optimise(problem, Nsga2Settings(4000, 2));
    EXPECT_EQ(r.evaluations, 4000);
    EXPECT_EQ(r.evaluations, problem.evaluated.load());
    EXPECT_EQ(r.stop_reason, "max evaluations");
    ASSERT_GE(r.pareto_front.size(), 30u);
    // On the analytic front f2 = 1 - sqrt(f1) within 0.02 (g within about 1.02; the members
    // found are within 0.006 of it).
    double previous_f1 = -1, largest_gap = 0;
    for (const int index : r.pareto_front) {
      const Evaluation& e = Record(r, index).evaluation;
      const double f1 = e.objective, f2 = Metric(e, "f2");
      EXPECT_NEAR(f2, 1 - std::sqrt(f1), 0.02) << "evaluation " << index << ", f1 " << f1;
      ASSERT_GT(f1, previous_f1) << "not in ascending first objective";
      if (previous_f1 >= 0) largest_gap = std::max(largest_gap, f1 - previous_f1);
      previous_f1 = f1;
    }
    // It spans f1 from below 0.05 to above 0.95, with no hole wider than 0.05 (the widest
    // found is 0.013).
    EXPECT_LT(Record(r, r.pareto_front.front()).evaluation.objective, 0.05);
    EXPECT_GT(Record(r, r.pareto_front.back()).evaluation.objective, 0.95);
    EXPECT_LT(largest_gap, 0.05);
    // The best is of the least first objective, as for any run: the front's first member's
    // (the earliest of those of f1 = 0, where the front's is the least f2 of them).
    EXPECT_EQ(r.best.evaluation.objective, Record(r, r.pareto_front.front()).evaluation.objective);
  }
}

TEST(ParetoSearch, AConstraintCutsOffPartOfTheFrontAndNoMemberViolatesIt) {
  const Zdt1 problem(4, 0.3);
  const OptimiseResult r = Optimise(problem, Nsga2Settings(4000, 2));
  ASSERT_GE(r.pareto_front.size(), 20u);
  int infeasible = 0;
  for (const EvaluationRecord& h : r.history) infeasible += h.evaluation.objective < 0.3 ? 1 : 0;
  EXPECT_GT(infeasible, 0) << "the search never tried the part cut off";
  for (const int index : r.pareto_front) {
    const Evaluation& e = Record(r, index).evaluation;
    ASSERT_LE(e.constraints.at(0), 0.0) << "evaluation " << index;
    EXPECT_NEAR(Metric(e, "f2"), 1 - std::sqrt(e.objective), 0.02);
  }
  // What is left of the front: f1 from the cut (within 0.02) to above 0.9.
  EXPECT_LT(Record(r, r.pareto_front.front()).evaluation.objective, 0.32);
  EXPECT_GT(Record(r, r.pareto_front.back()).evaluation.objective, 0.9);
  EXPECT_TRUE(r.feasible);
  EXPECT_GE(r.best.evaluation.objective, 0.3);
}

// A feasible (constraint 0 or below) or infeasible record of the problem's objective and
// the metrics cost (minimised) and margin (maximised).
EvaluationRecord Made(int index, double objective, double cost, double margin,
                      double constraint = -0.1) {
  EvaluationRecord r;
  r.index = index;
  r.evaluation.ok = true;
  r.evaluation.objective = objective;
  r.evaluation.constraints = {constraint};
  r.evaluation.metrics = {{"cost", cost}, {"margin", margin}};
  return r;
}

TEST(ParetoSearch, TheFrontOfAHistoryByHand) {
  // As minimised vectors (objective, cost, -margin):
  std::vector<EvaluationRecord> h = {
      Made(1, 1, 5, 0.2),         // (1, 5, -0.2): front
      Made(2, 2, 3, 0.2),         // (2, 3, -0.2): front
      Made(3, 2, 4, 0.1),         // dominated by 2
      Made(4, 3, 3, 0.5),         // dominated by 12, the later one
      Made(5, 0.5, 1, 0.9, 0.1),  // would dominate all, but violates its constraint
      Made(6, 0, 0, 1),           // failed (below)
      Made(7, 1, 5, 0.2),         // equal to 1: the earlier is the member
      Made(8, 0.9, 6, 0.1),       // the least objective: front
      Made(9, 0.1, 0, 1),         // does not report margin (below)
      Made(10, 4, 2.5, 0.05),     // the least cost but 13's: front
      Made(11, 4, 2.5, 0.01),     // dominated by 10, margin being maximised
      Made(12, 3, 3, 0.6),        // front
      Made(13, 5, 2, 0, 0.0),     // constraint exactly 0 is satisfied: front
  };
  h[5].evaluation.ok = false;
  h[5].evaluation.failure = "diverged";
  h[8].evaluation.metrics = {{"cost", 0}};
  EXPECT_EQ(ParetoFront(h, {"cost", "-margin"}), (std::vector<int>{8, 1, 2, 12, 10, 13}));
  // Margin minimised instead: 11 dominates 10, 2 dominates 4 and 12, and 3 joins.
  EXPECT_EQ(ParetoFront(h, {"cost", "margin"}), (std::vector<int>{8, 1, 2, 3, 11, 13}));
  // One objective: the feasible minimum only (9, which reports no margin, counts now).
  EXPECT_EQ(ParetoFront(h, {}), (std::vector<int>{9}));

  std::vector<double> v;
  std::string why;
  EXPECT_TRUE(ObjectiveVector(h[0].evaluation, {"cost", "-margin"}, &v, &why));
  EXPECT_EQ(v, (std::vector<double>{1, 5, -0.2}));
  EXPECT_FALSE(ObjectiveVector(h[8].evaluation, {"cost", "-margin"}, &v, &why));
  EXPECT_NE(why.find("margin"), std::string::npos) << why;
  EXPECT_TRUE(Dominates({1, 2}, {1, 3}));
  EXPECT_FALSE(Dominates({1, 2}, {1, 2}));
  EXPECT_FALSE(Dominates({1, 3}, {2, 2}));
}

TEST(ParetoSearch, ARunIsTheSameOnOneAndOnTwoWorkers) {
  const OptimiseResult one = Optimise(Zdt1(4), Nsga2Settings(1200, 1));
  const OptimiseResult two = Optimise(Zdt1(4), Nsga2Settings(1200, 2));
  ASSERT_FALSE(one.pareto_front.empty());
  ExpectSameParetoRun(one, two);
}

TEST(ParetoSearch, ARunHandedItsFirstEvaluationsEndsAsTheWholeRun) {
  const OptimiseResult whole = Optimise(Zdt1(4, 0.3), Nsga2Settings(1200, 2));
  for (const int cut : {40, 517}) {  // after the first population; inside a generation
    SCOPED_TRACE(cut);
    OptimiseHooks hooks;
    hooks.recorded.assign(whole.history.begin(), whole.history.begin() + cut);
    int replayed = 0;
    hooks.progress = [&](const EvaluationRecord& latest, const EvaluationRecord&) {
      replayed += latest.replayed ? 1 : 0;
    };
    const Zdt1 problem(4, 0.3);
    const OptimiseResult resumed = Optimise(problem, Nsga2Settings(1200, 2), hooks);
    ExpectSameParetoRun(whole, resumed);
    EXPECT_EQ(replayed, cut);
    EXPECT_EQ(problem.evaluated.load(), whole.evaluations - cut);
  }
}

TEST(ParetoSearch, AMetricTheProblemDoesNotReportFailsTheEvaluationsNotTheRun) {
  OptimiserSettings s = Nsga2Settings(200, 2);
  s.extra_objectives = {"f2", "-no_such_metric"};
  const OptimiseResult r = Optimise(Zdt1(3), s);
  EXPECT_EQ(r.evaluations, 200);
  for (const EvaluationRecord& h : r.history) {
    ASSERT_FALSE(h.evaluation.ok);
    EXPECT_NE(h.evaluation.failure.find("no_such_metric"), std::string::npos);
  }
  EXPECT_TRUE(r.pareto_front.empty());
  EXPECT_FALSE(r.feasible);
}

TEST(ParetoSearch, ASingleObjectiveRunHasNoFront) {
  OptimiserSettings s;
  s.algorithm = "sga";
  s.max_evaluations = 100;
  EXPECT_TRUE(Optimise(testing::HandSolved{}, s).pareto_front.empty());
}

TEST(ParetoSearch, SettingsThatCannotWorkAreRefusedNamingTheField) {
  const auto field_of = [](const OptimiserSettings& s) -> std::string {
    try {
      CheckSettings(s);
    } catch (const InvalidSetting& e) {
      return e.field() + " | " + e.what();
    }
    return "accepted";
  };
  const auto starts_with = [](const std::string& s, const std::string& prefix) {
    return s.rfind(prefix, 0) == 0;
  };
  OptimiserSettings s = Nsga2Settings(400, 1);
  EXPECT_EQ(field_of(s), "accepted");
  s.extra_objectives = {"-peak_current_a", "smallest_joint_margin_rad", "a.b_2"};
  EXPECT_EQ(field_of(s), "accepted");

  s.extra_objectives.clear();  // nsga2 without a second objective
  EXPECT_TRUE(starts_with(field_of(s), "extra_objectives | ")) << field_of(s);
  EXPECT_NE(field_of(s).find("-smallest_joint_margin_rad"), std::string::npos)
      << "names the allowed form";
  for (const char* malformed : {"", "-", "--f2", "peak current", "f2;", "+f2"}) {
    SCOPED_TRACE(malformed);
    s.extra_objectives = {malformed};
    EXPECT_TRUE(starts_with(field_of(s), "extra_objectives | ")) << field_of(s);
  }
  s.extra_objectives = {"f2", "-f2"};  // the same metric twice
  EXPECT_TRUE(starts_with(field_of(s), "extra_objectives | ")) << field_of(s);
  s.extra_objectives = {std::string(kMaxMetricName + 1, 'a')};
  EXPECT_TRUE(starts_with(field_of(s), "extra_objectives | ")) << field_of(s);

  s.extra_objectives = {"f2"};
  s.population = 30;  // not a multiple of 4
  EXPECT_TRUE(starts_with(field_of(s), "population | ")) << field_of(s);
  EXPECT_NE(field_of(s).find("multiple of 4"), std::string::npos);
  s.population = 0;  // the default, 24
  EXPECT_EQ(field_of(s), "accepted");
  s.max_evaluations = 20;  // not one whole population
  EXPECT_TRUE(starts_with(field_of(s), "max_evaluations | ")) << field_of(s);

  OptimiserSettings single = Nsga2Settings(400, 1);
  single.algorithm = "pso_gen";  // single-objective, with an extra objective
  EXPECT_TRUE(starts_with(field_of(single), "extra_objectives | ")) << field_of(single);
  single.algorithm = "cobyla";
  EXPECT_TRUE(starts_with(field_of(single), "extra_objectives | ")) << field_of(single);
  // Optimise checks first: nothing is evaluated.
  const Zdt1 problem(3);
  EXPECT_THROW(Optimise(problem, single), InvalidSetting);
  EXPECT_EQ(problem.evaluated.load(), 0);
}

}  // namespace
}  // namespace kurmet::tuner
