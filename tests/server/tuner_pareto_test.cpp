// nsga2 as a TunerService job: a spec without its further objectives, with one the jump
// does not report, or with one for a single-objective algorithm is INVALID_ARGUMENT naming
// spec.extra_objectives; a small nsga2 jump job ends with a Pareto front that is exactly the
// safe evaluations of its table that no other dominates (checked here on the table's own
// values), each point's parameters and objectives those the table has, and its best still a
// jump file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "tests/server/in_process_server.hpp"
#include "tests/server/job_support.hpp"

namespace kurmet::testing {
namespace {

// Random jumps in the tuning bounds are rarely safe (about 1 in 100): 8 generations of 8
// with seed 6 find 12 on the front, in well under a second.
constexpr int kNsga2Evaluations = 64;

v1::SubmitJobRequest Nsga2JumpRequest() {
  v1::SubmitJobRequest r = JumpJobRequest(kNsga2Evaluations, "nsga2", 6);
  r.mutable_spec()->set_population(8);
  r.mutable_spec()->set_workers(2);
  r.mutable_spec()->add_extra_objectives("peak_current_a");
  r.mutable_spec()->add_extra_objectives("-smallest_joint_margin_rad");
  return r;
}

// Minimised: the objective, the peak current, minus the smallest margin.
std::vector<double> MinimisedObjectives(const v1::EvaluationRow& row) {
  std::vector<double> v = {row.objective(), std::nan(""), std::nan("")};
  for (const v1::NamedValue& m : row.metrics()) {
    if (m.name() == "peak_current_a") v[1] = m.value();
    if (m.name() == "smallest_joint_margin_rad") v[2] = -m.value();
  }
  return v;
}

bool NoWorseAndBetterInOne(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    better = better || a[k] < b[k];
  }
  return better;
}

bool Safe(const v1::EvaluationRow& row) {
  bool safe = row.ok();
  for (double c : row.constraints()) safe = safe && c <= 0;
  return safe;
}

class TunerParetoTest : public InProcessServerTest {
 protected:
  std::unique_ptr<v1::TunerService::Stub> tuner_ =
      v1::TunerService::NewStub(runtime_.InProcessChannel());

  std::string RefusedField(const v1::SubmitJobRequest& request) {
    google::longrunning::Operation op;
    const grpc::Status s = SubmitJob(*tuner_, request, op);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    return ErrorInfoOf(s).metadata["field"];
  }

  std::map<int, v1::EvaluationRow> Table(const std::string& name) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::ListEvaluationsRequest request;
    request.set_name(name);
    v1::ListEvaluationsResponse response;
    EXPECT_TRUE(tuner_->ListEvaluations(&context, request, &response).ok());
    EXPECT_TRUE(response.next_page_token().empty());
    std::map<int, v1::EvaluationRow> rows;
    for (const v1::EvaluationRow& row : response.evaluations()) rows[row.index()] = row;
    parameter_names_.assign(response.parameter_names().begin(), response.parameter_names().end());
    return rows;
  }
  std::vector<std::string> parameter_names_;
};

TEST_F(TunerParetoTest, Nsga2WithoutUsableFurtherObjectivesIsRefusedNamingTheField) {
  v1::SubmitJobRequest r = Nsga2JumpRequest();
  r.mutable_spec()->clear_extra_objectives();
  EXPECT_EQ(RefusedField(r), "spec.extra_objectives");
  r = Nsga2JumpRequest();
  r.mutable_spec()->add_extra_objectives("-no_such_metric");  // not one the jump reports
  EXPECT_EQ(RefusedField(r), "spec.extra_objectives");
  r = Nsga2JumpRequest();
  r.mutable_spec()->set_algorithm("cobyla");  // one objective only
  EXPECT_EQ(RefusedField(r), "spec.extra_objectives");
  r = Nsga2JumpRequest();
  r.mutable_spec()->set_population(10);  // not a multiple of 4
  EXPECT_EQ(RefusedField(r), "spec.population");
}

TEST_F(TunerParetoTest, AnNsga2JobsFrontIsTheSafeEvaluationsNoneDominates) {
  google::longrunning::Operation submitted;
  const grpc::Status s = SubmitJob(*tuner_, Nsga2JumpRequest(), submitted);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const auto spec = MetadataOf(submitted).spec();
  ASSERT_EQ(spec.extra_objectives_size(), 2);
  EXPECT_EQ(spec.extra_objectives(1), "-smallest_joint_margin_rad");
  const auto op = WaitJobDone(*tuner_, submitted.name());
  ASSERT_TRUE(op.done());
  ASSERT_EQ(MetadataOf(op).state(), v1::JOB_STATE_SUCCEEDED) << op.error().message();
  const v1::TuningResult r = ResultOf(op);
  EXPECT_EQ(r.evaluations(), kNsga2Evaluations);
  const std::map<int, v1::EvaluationRow> table = Table(submitted.name());
  ASSERT_EQ(table.size(), static_cast<std::size_t>(kNsga2Evaluations));
  const auto safe = std::count_if(table.begin(), table.end(),
                                  [](const auto& entry) { return Safe(entry.second); });
  ASSERT_GE(safe, 2) << "too few safe evaluations to make a front of: pick another seed";
  ASSERT_GT(r.pareto_front_size(), 0) << "the result has no front";
  EXPECT_LE(r.pareto_front_size(), safe);
  EXPECT_EQ(r.pareto_front_total(), r.pareto_front_size());
  std::vector<std::vector<double>> front;
  double last_objective = -1e300;
  for (const v1::ParetoPoint& p : r.pareto_front()) {
    ASSERT_EQ(table.count(p.index()), 1u) << p.index();
    const v1::EvaluationRow& row = table.at(p.index());
    EXPECT_TRUE(Safe(row)) << "evaluation " << p.index() << " is on the front, unsafe";
    ASSERT_EQ(p.params_size(), row.x_size());
    for (int i = 0; i < p.params_size(); ++i) {
      EXPECT_EQ(p.params(i).name(), parameter_names_.at(static_cast<std::size_t>(i)));
      EXPECT_EQ(p.params(i).value(), row.x(i));
    }
    // As reported: the margin not negated.
    const std::vector<double> v = MinimisedObjectives(row);
    ASSERT_EQ(p.objectives_size(), 3);
    EXPECT_EQ(p.objectives(0).name(), "objective");
    EXPECT_EQ(p.objectives(0).value(), v[0]);
    EXPECT_EQ(p.objectives(1).name(), "peak_current_a");
    EXPECT_EQ(p.objectives(1).value(), v[1]);
    EXPECT_EQ(p.objectives(2).name(), "smallest_joint_margin_rad");
    EXPECT_EQ(p.objectives(2).value(), -v[2]);
    EXPECT_GE(v[0], last_objective) << "the front is in ascending objective";
    last_objective = v[0];
    front.push_back(v);
  }
  // Mutually non-dominated, and every safe evaluation off the front is dominated by (or
  // equal to) a point on it.
  for (std::size_t a = 0; a < front.size(); ++a) {
    for (std::size_t b = 0; b < front.size(); ++b) {
      EXPECT_FALSE(NoWorseAndBetterInOne(front[a], front[b]))
          << "front point " << a << " dominates front point " << b;
    }
  }
  for (const auto& [index, row] : table) {
    if (!Safe(row)) continue;
    const std::vector<double> v = MinimisedObjectives(row);
    const bool covered = std::any_of(front.begin(), front.end(), [&](const auto& f) {
      return f == v || NoWorseAndBetterInOne(f, v);
    });
    EXPECT_TRUE(covered) << "safe evaluation " << index << " is neither on the front nor dominated";
  }
  // The best is the front's least objective, and still a jump file.
  ASSERT_TRUE(r.constraints_ok());
  EXPECT_EQ(r.best_objective(), front.front()[0]);
  EXPECT_FALSE(r.params_yaml().empty());
}

}  // namespace
}  // namespace kurmet::testing
