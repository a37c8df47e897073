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

// The objective of a rule no test hop measured (NaN errors): it ranks last.
constexpr double kUnmeasuredObjective = 1e9;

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
  const double worst = std::max(std::abs(t.height_error_m) / training.height_tolerance_m,
                                std::abs(t.velocity_error_m_s) / training.velocity_tolerance_m_s);
  e.objective = std::isfinite(worst) ? worst : kUnmeasuredObjective;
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
  if (!e.ok || record.x.size() != 2) return std::nullopt;
  const auto metric = [&](const char* name, double* out) {
    const double* found = FindMetric(e, name);
    if (found) *out = *found;
    return found != nullptr;
  };
  control::TrainedRule t;
  double iterations = 0, converged = 0;
  bool complete = metric("thrust_comm_motor_rad", &t.outputs.thrust_comm_motor_rad) &&
                  metric("thrust_diff_motor_rad", &t.outputs.thrust_diff_motor_rad) &&
                  metric("iterations", &iterations) && metric("converged", &converged) &&
                  metric("height_error_m", &t.training.height_error_m) &&
                  metric("velocity_error_m_s", &t.training.velocity_error_m_s);
  for (int k = 0; k < 4 && complete; ++k)
    complete = metric(kSensitivityNames[k], &t.sensitivity[k]);
  if (!complete) return std::nullopt;
  t.training.iterations = static_cast<int>(iterations);
  t.training.converged = converged != 0;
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
  // The record as the job's progress first (a resumed job shows what it has).
  for (const EvaluationRecord& r : hooks.recorded) {
    if (hooks.progress) hooks.progress(r, r);
    result.best = r;
  }
  // The training calls these one at a time; a rule's clock starts when the training asks
  // the record for it, just before it trains it on that thread.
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
