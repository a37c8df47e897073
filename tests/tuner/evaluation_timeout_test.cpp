// The per-evaluation timeout: an evaluation that runs past it stops and is a failed one,
// named so, while the run goes on; the jump's and the calibration's simulations both stop
// for it; a timeout out of range is refused naming the field; a job's spec keeps it.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tuner/drop_log.hpp"
#include "tuner/evaluation_deadline.hpp"
#include "tuner/job_problem.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {
namespace {

// x < 0 evaluates at once; x >= 0 runs until its deadline passes (or 5 s, a hang).
class SlowWhenPositive final : public Problem {
 public:
  std::vector<std::string> parameter_names() const override { return {"x"}; }
  std::vector<double> lower() const override { return {-1}; }
  std::vector<double> upper() const override { return {1}; }
  std::vector<double> start() const override { return {-0.5}; }
  std::vector<std::string> constraint_names() const override { return {}; }
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t) const override {
    Evaluation e;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (x[0] >= 0 && std::chrono::steady_clock::now() < give_up) {
      if (EvaluationDeadline::Passed()) {
        e.failure = EvaluationDeadline::Failure();
        return e;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    e.ok = true;
    e.objective = x[0] * x[0];
    return e;
  }
};

TEST(EvaluationTimeout, AnEvaluationPastItFailsNamedSoAndTheRunGoesOn) {
  OptimiserSettings s;
  s.algorithm = "direct";  // samples both sides of 0
  s.max_evaluations = 9;
  s.evaluation_timeout_s = 0.02;
  const SlowWhenPositive problem;
  const OptimiseResult r = Optimise(problem, s);
  EXPECT_EQ(r.evaluations, 9);
  int timed_out = 0;
  for (const EvaluationRecord& e : r.history) {
    if (e.x[0] < 0) {
      EXPECT_TRUE(e.evaluation.ok) << e.evaluation.failure;
      continue;
    }
    ++timed_out;
    EXPECT_FALSE(e.evaluation.ok);
    EXPECT_EQ(e.evaluation.failure, "timed out: the evaluation ran longer than 0.02 s");
    EXPECT_GE(e.duration_s, 0.02);
    EXPECT_LT(e.duration_s, 2.0);  // not the 5 s hang
  }
  EXPECT_GT(timed_out, 0);
  EXPECT_TRUE(r.feasible);
  EXPECT_LT(r.best.x[0], 0);
}

TEST(EvaluationTimeout, NoDeadlineOutsideAnEvaluationAndNestedScopesRestore) {
  EXPECT_FALSE(EvaluationDeadline::Passed());
  {
    const EvaluationDeadline outer(1e-9);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_TRUE(EvaluationDeadline::Passed());
    {
      const EvaluationDeadline none(0);
      EXPECT_FALSE(EvaluationDeadline::Passed());
    }
    EXPECT_TRUE(EvaluationDeadline::Passed());
  }
  EXPECT_FALSE(EvaluationDeadline::Passed());
}

TEST(EvaluationTimeout, TheJumpsAndTheCalibrationsSimulationsStopForIt) {
  JobSpec jump;
  jump.kind = "jump";
  const JobProblem jp = MakeJobProblem(jump, JobEnvironment{});
  {
    const EvaluationDeadline deadline(1e-6);  // a jump takes milliseconds
    const Evaluation e = jp.problem->Evaluate(jp.problem->start(), 1);
    EXPECT_FALSE(e.ok);
    EXPECT_EQ(e.failure.rfind("timed out", 0), 0u) << e.failure;
  }
  const Evaluation e = jp.problem->Evaluate(jp.problem->start(), 1);  // no deadline now
  EXPECT_TRUE(e.ok) << e.failure;

  JobSpec calibrate;
  calibrate.kind = "calibrate";
  calibrate.optimiser.algorithm = "ipopt";
  control::DropSpec drop;
  drop.duration_s = 0.3;
  calibrate.calibration.log_csv =
      SimulateDropLog(std::make_shared<const plant::PlantModel>(
                          plant::LoadPlantModel(plant::DefaultPlantConfigPath())),
                      plant::NamedIntegrator("default"), drop, 0.0, 1);
  calibrate.calibration.fit = {"usea.pretension_torque_nm"};
  const JobProblem cp = MakeJobProblem(calibrate, JobEnvironment{});
  {
    const EvaluationDeadline deadline(1e-6);
    const Evaluation c = cp.problem->Evaluate(cp.problem->start(), 1);
    EXPECT_FALSE(c.ok);
    EXPECT_EQ(c.failure.rfind("timed out", 0), 0u) << c.failure;
  }
  EXPECT_TRUE(cp.problem->Evaluate(cp.problem->start(), 1).ok);
}

TEST(EvaluationTimeout, OutOfRangeIsRefusedNamingTheFieldAndAJobSpecKeepsIt) {
  OptimiserSettings s;
  s.evaluation_timeout_s = -1;
  try {
    CheckSettings(s);
    ADD_FAILURE() << "a negative timeout was accepted";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.field(), "evaluation_timeout_s");
  }
  JobSpec spec;
  spec.optimiser.evaluation_timeout_s = 2.5;
  EXPECT_EQ(JobSpecFromJson(JobSpecToJson(spec)).optimiser.evaluation_timeout_s, 2.5);
  nlohmann::json old = JobSpecToJson(spec);
  old.erase("evaluation_timeout_s");  // a spec stored before the timeout existed
  EXPECT_EQ(JobSpecFromJson(old).optimiser.evaluation_timeout_s, 0.0);
}

}  // namespace
}  // namespace kurmet::tuner
