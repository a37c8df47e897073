// nsga2 as a job, on the tuner's side: a spec's extra objectives are stored with it (a spec
// stored before them loads with none) and checked, naming the field, against the algorithm
// and the metrics the kind's problem reports (the jump's are those it reports); a job's
// result carries the front with each point's parameters and objectives, a maximised one as
// the problem reported it, and keeps at most kMaxResultParetoPoints of a larger front, those
// of least objective.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "tuner/job_problem.hpp"
#include "tuner/jump_tuning.hpp"
#include "tuner/pareto_front.hpp"

namespace kurmet::tuner {
namespace {

JobSpec Nsga2JumpSpec() {
  JobSpec spec;
  spec.kind = "jump";
  spec.optimiser.algorithm = "nsga2";
  spec.optimiser.population = 8;
  spec.optimiser.max_evaluations = 16;
  spec.optimiser.extra_objectives = {"peak_current_a", "-smallest_joint_margin_rad"};
  return spec;
}

std::string RefusedField(const JobSpec& spec) {
  try {
    MakeJobProblem(spec, {});
  } catch (const InvalidJob& e) {
    return e.field();
  }
  return "accepted";
}

// Two parameters; the objective is a, the metrics are "cost" = b and "reach" = 1 - a - b.
// The constraint a - 0.9 <= 0 makes a > 0.9 unsafe.
class TwoMetrics final : public Problem {
 public:
  std::vector<std::string> parameter_names() const override { return {"a", "b"}; }
  std::vector<double> lower() const override { return {0, 0}; }
  std::vector<double> upper() const override { return {1, 1}; }
  std::vector<double> start() const override { return {0.5, 0.5}; }
  std::vector<std::string> constraint_names() const override { return {"a - 0.9"}; }
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t) const override {
    Evaluation e;
    e.ok = true;
    e.objective = x[0];
    e.constraints = {x[0] - 0.9};
    e.metrics = {{"cost", x[1]}, {"reach", 1 - x[0] - x[1]}};
    return e;
  }
};

// A run's result made by hand: evaluation i (1-based) at points[i - 1], its front worked
// out by ParetoFront.
OptimiseResult HandRun(const Problem& problem, const std::vector<std::vector<double>>& points,
                       const std::vector<std::string>& extra_objectives) {
  OptimiseResult r;
  for (const std::vector<double>& x : points) {
    EvaluationRecord record;
    record.index = static_cast<int>(r.history.size()) + 1;
    record.x = x;
    record.evaluation = problem.Evaluate(x, 0);
    r.history.push_back(record);
  }
  r.evaluations = static_cast<int>(r.history.size());
  r.best = r.history.front();
  r.feasible = true;
  r.stop_reason = "max evaluations";
  r.pareto_front = ParetoFront(r.history, extra_objectives);
  return r;
}

TEST(JobPareto, ASpecsExtraObjectivesAreStoredAndAnOlderSpecLoadsWithNone) {
  const JobSpec spec = Nsga2JumpSpec();
  nlohmann::json stored = JobSpecToJson(spec);
  EXPECT_EQ(JobSpecFromJson(stored).optimiser.extra_objectives, spec.optimiser.extra_objectives);
  EXPECT_EQ(JobSpecToJson(JobSpecFromJson(stored)), stored);
  // A spec stored before multi-objective jobs has no such key.
  stored.erase("extra_objectives");
  stored["algorithm"] = "cobyla";
  const JobSpec older = JobSpecFromJson(stored);
  EXPECT_TRUE(older.optimiser.extra_objectives.empty());
  EXPECT_NO_THROW(CheckJobSpec(older));
  stored["extra_objectives"] = "peak_current_a";  // not a list
  EXPECT_THROW(JobSpecFromJson(stored), std::runtime_error);
}

TEST(JobPareto, ExtraObjectivesAreCheckedAgainstTheAlgorithmAndTheProblemsMetrics) {
  JobSpec s = Nsga2JumpSpec();
  EXPECT_EQ(RefusedField(s), "accepted");
  s.optimiser.extra_objectives.clear();  // nsga2 needs one
  EXPECT_EQ(RefusedField(s), "extra_objectives");
  s = Nsga2JumpSpec();
  s.optimiser.extra_objectives = {"-no_such_metric"};  // every evaluation would fail
  EXPECT_EQ(RefusedField(s), "extra_objectives");
  s = Nsga2JumpSpec();
  s.optimiser.extra_objectives = {"peak current"};
  EXPECT_EQ(RefusedField(s), "extra_objectives");
  s = Nsga2JumpSpec();
  s.optimiser.algorithm = "cobyla";  // one objective
  EXPECT_EQ(RefusedField(s), "extra_objectives");
  s = Nsga2JumpSpec();
  s.optimiser.population = 10;  // nsga2's is a multiple of 4
  EXPECT_EQ(RefusedField(s), "population");
}

TEST(JobPareto, TheJumpProblemReportsTheMetricsItDeclares) {
  const JobProblem jp = MakeJobProblem(Nsga2JumpSpec(), {});
  const Evaluation e = jp.problem->Evaluate(jp.problem->start(), 1);
  ASSERT_TRUE(e.ok) << e.failure;
  std::set<std::string> reported;
  for (const auto& [name, value] : e.metrics) reported.insert(name);
  const std::vector<std::string> declared = jp.problem->metric_names();
  EXPECT_EQ(reported, std::set<std::string>(declared.begin(), declared.end()));
  EXPECT_EQ(jp.extra_objectives, Nsga2JumpSpec().optimiser.extra_objectives);
}

TEST(JobPareto, AResultCarriesTheFrontWithEachPointsParametersAndObjectives) {
  JobProblem jp;
  jp.problem = std::make_shared<const TwoMetrics>();
  jp.extra_objectives = {"cost", "-reach"};
  // Minimised: (a, b, a + b - 1). Evaluation 3 is worse than 1 in all three, 4 would be on
  // the front (no b is less) but is unsafe; 1 and 2 trade a against b.
  const OptimiseResult r = HandRun(*jp.problem,
                                   {{0.3, 0.2},    // 1: (0.3, 0.2, -0.5)
                                    {0.1, 0.5},    // 2: (0.1, 0.5, -0.4)
                                    {0.4, 0.3},    // 3: (0.4, 0.3, -0.3)
                                    {0.95, 0.0}},  // 4: (0.95, 0, -0.05), a > 0.9
                                   jp.extra_objectives);
  ASSERT_EQ(r.pareto_front, (std::vector<int>{2, 1}));
  const nlohmann::json j = JobResult(jp, r);
  ASSERT_TRUE(j.contains("pareto_front"));
  EXPECT_EQ(j.at("pareto_front_total"), 2);
  const nlohmann::json& front = j.at("pareto_front");
  ASSERT_EQ(front.size(), 2u);
  EXPECT_EQ(front[0].at("index"), 2);
  EXPECT_EQ(front[0].at("params"), nlohmann::json::parse(R"([["a", 0.1], ["b", 0.5]])"));
  EXPECT_EQ(front[1].at("index"), 1);
  // The objective, then each metric by name, reach as reported (not negated).
  const nlohmann::json& o = front[1].at("objectives");
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0], nlohmann::json::parse(R"(["objective", 0.3])"));
  EXPECT_EQ(o[1], nlohmann::json::parse(R"(["cost", 0.2])"));
  EXPECT_EQ(o[2][0], "reach");
  EXPECT_DOUBLE_EQ(o[2][1].get<double>(), 0.5);

  // A single-objective result has no front.
  jp.extra_objectives.clear();
  OptimiseResult single = r;
  single.pareto_front.clear();
  EXPECT_FALSE(JobResult(jp, single).contains("pareto_front"));
}

TEST(JobPareto, AResultKeepsTheFrontsPointsOfLeastObjectiveAndSaysHowManyThereWere) {
  JobProblem jp;
  jp.problem = std::make_shared<const TwoMetrics>();
  // Minimised: (a, -b). Along a = b each point trades one for the other: all are on the front.
  jp.extra_objectives = {"-cost"};
  constexpr int kPoints = static_cast<int>(kMaxResultParetoPoints) + 200;
  std::vector<std::vector<double>> points;
  for (int i = kPoints; i >= 1; --i) {  // the last evaluations have the least objective
    const double t = 0.8 * i / kPoints;
    points.push_back({t, t});
  }
  const OptimiseResult r = HandRun(*jp.problem, points, jp.extra_objectives);
  ASSERT_EQ(r.pareto_front.size(), static_cast<std::size_t>(kPoints));
  const nlohmann::json j = JobResult(jp, r);
  EXPECT_EQ(j.at("pareto_front_total"), kPoints);
  const nlohmann::json& front = j.at("pareto_front");
  ASSERT_EQ(front.size(), kMaxResultParetoPoints);
  EXPECT_EQ(front.front().at("index"), kPoints);  // the least objective
  double last = -1;
  for (const nlohmann::json& p : front) {
    const double objective = p.at("objectives")[0][1].get<double>();
    EXPECT_GT(objective, last);
    last = objective;
  }
  EXPECT_LT(last, 0.8 * (kMaxResultParetoPoints + 1) / kPoints);  // none of the 200 highest
}

}  // namespace
}  // namespace kurmet::tuner
