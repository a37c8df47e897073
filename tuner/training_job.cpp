#include "tuner/training_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

namespace kurmet::tuner {
namespace {

constexpr const char* kSensitivityNames[] = {"sensitivity.dh_dcomm", "sensitivity.dh_ddiff",
                                             "sensitivity.dv_dcomm", "sensitivity.dv_ddiff"};

}  // namespace

std::vector<std::string> RuleRecordProblem::metric_names() const {
  std::vector<std::string> names = {
      "thrust_comm_motor_rad", "thrust_diff_motor_rad", "iterations", "converged",
      "height_error_m",        "velocity_error_m_s"};
  for (const char* n : kSensitivityNames) names.emplace_back(n);
  return names;
}

Evaluation RuleRecordProblem::Evaluate(const std::vector<double>&, std::uint64_t) const {
  Evaluation e;
  e.failure = "a training job's rules are trained from the rules before them, by the job";
  return e;
}

EvaluationRecord TrainedRuleRecord(int index, int pass, int rule,
                                   const control::TrainedRule& trained,
                                   const control::TrainingParameters& training) {
  EvaluationRecord r;
  r.index = index;
  r.x = {static_cast<double>(pass), static_cast<double>(rule)};
  r.seed = 0;
  Evaluation& e = r.evaluation;
  e.ok = true;
  const control::fuzzy::RuleTraining& t = trained.training;
  // A rule with no test hop measured (NaN errors) ranks last.
  const double worst = std::max(std::abs(t.height_error_m) / training.height_tolerance_m,
                                std::abs(t.velocity_error_m_s) / training.velocity_tolerance_m_s);
  e.objective = std::isfinite(worst) ? worst : 1e9;
  e.metrics = {{"thrust_comm_motor_rad", trained.outputs.thrust_comm_motor_rad},
               {"thrust_diff_motor_rad", trained.outputs.thrust_diff_motor_rad},
               {"iterations", static_cast<double>(t.iterations)},
               {"converged", t.converged ? 1.0 : 0.0},
               {"height_error_m", t.height_error_m},
               {"velocity_error_m_s", t.velocity_error_m_s}};
  for (int k = 0; k < 4; ++k) e.metrics.emplace_back(kSensitivityNames[k], trained.sensitivity[k]);
  return r;
}

std::optional<control::TrainedRule> TrainedRuleOf(const EvaluationRecord& record) {
  const Evaluation& e = record.evaluation;
  if (!e.ok || record.x.size() != 2 || e.metrics.size() != 10) return std::nullopt;
  control::TrainedRule t;
  t.outputs.thrust_comm_motor_rad = e.metrics[0].second;
  t.outputs.thrust_diff_motor_rad = e.metrics[1].second;
  t.training.iterations = static_cast<int>(e.metrics[2].second);
  t.training.converged = e.metrics[3].second != 0;
  t.training.height_error_m = e.metrics[4].second;
  t.training.velocity_error_m_s = e.metrics[5].second;
  for (int k = 0; k < 4; ++k) t.sensitivity[k] = e.metrics[6 + k].second;
  return t;
}

OptimiseResult RunTrainingJob(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const control::HoppingParameters& parameters, int threads,
                              const OptimiseHooks& hooks, TrainingJobOutcome* outcome) {
  std::map<std::pair<int, int>, control::TrainedRule> record;
  for (const EvaluationRecord& r : hooks.recorded) {
    const auto trained = TrainedRuleOf(r);
    if (!trained) {
      throw std::runtime_error("evaluation " + std::to_string(r.index) +
                               " of the record is not a trained rule");
    }
    record[{static_cast<int>(r.x[0]), static_cast<int>(r.x[1])}] = *trained;
  }
  OptimiseResult result;
  int index = static_cast<int>(hooks.recorded.size());
  if (!hooks.recorded.empty()) result.best = hooks.recorded.back();
  // The training calls these one at a time; the clock starts again at each rule's start
  // (the threads overlap, so a rule's duration is measured from the previous rule's end
  // on the same thread: close enough for the job's evaluation time and ETA).
  std::mutex mutex;
  std::map<std::thread::id, std::chrono::steady_clock::time_point> started;
  control::TrainingOptions options;
  options.threads = threads;
  options.cancelled = hooks.cancelled;
  options.recorded = [&](int pass, int rule) -> std::optional<control::TrainedRule> {
    std::lock_guard lock(mutex);
    started[std::this_thread::get_id()] = std::chrono::steady_clock::now();
    const auto found = record.find({pass, rule});
    if (found == record.end()) return std::nullopt;
    return found->second;
  };
  options.on_trained = [&](int pass, int rule, const control::TrainedRule& trained) {
    EvaluationRecord r = TrainedRuleRecord(++index, pass, rule, trained, parameters.training);
    {
      std::lock_guard lock(mutex);
      r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                   started[std::this_thread::get_id()])
                         .count();
    }
    if (hooks.finished) hooks.finished(r);
    if (hooks.progress) hooks.progress(r, r);
    result.best = r;
    ++result.evaluations;
  };
  control::fuzzy::Rulebase rulebase =
      control::TrainRulebase(model, integrator, parameters, options, &outcome->summary);
  result.evaluations += static_cast<int>(hooks.recorded.size());
  result.feasible = true;
  if (outcome->summary.cancelled) {
    result.stop_reason = "cancelled";
  } else {
    result.stop_reason = "completed";
    outcome->rulebase = std::move(rulebase);
  }
  return result;
}

}  // namespace kurmet::tuner
