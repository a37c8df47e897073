// Rulebase training as a tuner job (issue 11): Sec. 3.5's training
// (control/hopping/rulebase_training.hpp) for the job's plant and a hopping configuration,
// on the job's own simulated robots. Each rule trained in a pass is one of the job's
// evaluations, recorded as it ends: x is (pass, rule), the metrics are what the rule passes
// on (its outputs, its training record, its learnt sensitivity), bit for bit. A job resumed
// after a restart takes its recorded rules from the record and trains only the rest, so it
// ends with the rulebase the job not stopped would have made. The algorithm, budgets and
// seeds of the other kinds do not apply: a training trains every rule once per pass.
#pragma once

#include <memory>
#include <optional>

#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/rulebase_training.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

/// The problem a training job's evaluations belong to: it names their columns. Its
/// Evaluate fails (a rule is trained from the rules before it, by RunTrainingJob).
class RuleRecordProblem final : public Problem {
 public:
  static constexpr int kMaxRules = 9 * 9 * 9 * 9;  // nine centres an input at most
  explicit RuleRecordProblem(int passes) : passes_(passes) {}
  std::vector<std::string> parameter_names() const override { return {"pass", "rule"}; }
  std::vector<double> lower() const override { return {1, 0}; }
  std::vector<double> upper() const override {
    return {static_cast<double>(passes_), static_cast<double>(kMaxRules)};
  }
  std::vector<double> start() const override { return {1, 0}; }
  std::vector<std::string> constraint_names() const override { return {}; }
  /// thrust_comm_motor_rad, thrust_diff_motor_rad, iterations, converged (1 or 0),
  /// height_error_m, velocity_error_m_s, and the four sensitivity.* entries.
  std::vector<std::string> metric_names() const override;
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t seed) const override;

 private:
  int passes_;
};

/// A rule of a pass as a job's evaluation (index: its place in the job's record) and back;
/// the objective is its larger training error in units of its tolerance (at most 1:
/// converged). nullopt: not a training record.
EvaluationRecord TrainedRuleRecord(int index, int pass, int rule,
                                   const control::TrainedRule& trained,
                                   const control::TrainingParameters& training);
std::optional<control::TrainedRule> TrainedRuleOf(const EvaluationRecord& record);

struct TrainingJobOutcome {
  std::optional<control::fuzzy::Rulebase> rulebase;  // set when the training completed
  control::TrainingSummary summary;
};

/// Trains on `threads` threads (0: every core), taking hooks.recorded's rules from the
/// record, reporting every rule trained to hooks.finished and hooks.progress, stopping when
/// hooks.cancelled says so (stop_reason "cancelled"; else "completed"). The result's best
/// is the last rule recorded; *outcome receives the rulebase and the summary.
OptimiseResult RunTrainingJob(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const control::HoppingParameters& parameters, int threads,
                              const OptimiseHooks& hooks, TrainingJobOutcome* outcome);

}  // namespace kurmet::tuner
