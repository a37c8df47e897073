// On-line adaptation as a tuner job (issue 11): a hop profile hopped `runs` times on the
// job's own simulated robot with adaptation on (Sec. 3.6), each run starting from the
// adaptation the run before left, as the thesis' successive runs do (Table 4.2 reports the
// 2nd and the 5th). Each run is one of the job's evaluations, recorded as it ends: x is its
// number, the metrics its summary (Table 4.2's largest errors) and the adaptation it leaves
// (every adapted rule's two offsets and its update count, bit for bit), so a resumed job
// starts its next run from the recorded adaptation and runs no run twice. A run that falls
// still adapts the rules of the hops it made (as `kurmetctl hop --adapt` does) and the next
// run starts again from the held start.
#pragma once

#include <memory>
#include <optional>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/hop_profile.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

struct AdaptationJobSettings {
  std::shared_ptr<const plant::PlantModel> model;
  plant::IntegratorSettings integrator;
  control::HoppingParameters parameters;
  std::shared_ptr<const control::fuzzy::Rulebase> rulebase;
  std::shared_ptr<const control::fuzzy::Adaptation> start;  // the rulebase's centres
  control::HopProfile profile;
  double start_height_m = 0.58;
  int runs = 2;
};

/// The problem an adaptation job's evaluations belong to: it names their columns; the
/// objective is the run's steady max velocity error (1e9 without a steady hop). Its
/// Evaluate fails (a run starts from the adaptation the run before left, by the job).
class AdaptationRunProblem final : public Problem {
 public:
  explicit AdaptationRunProblem(int runs) : runs_(runs) {}
  std::vector<std::string> parameter_names() const override { return {"run"}; }
  std::vector<double> lower() const override { return {1}; }
  std::vector<double> upper() const override { return {static_cast<double>(runs_)}; }
  std::vector<double> start() const override { return {1}; }
  std::vector<std::string> constraint_names() const override { return {}; }
  /// completed (1 or 0), hops, steady_hops, steady_max_height_error_m,
  /// steady_max_velocity_error_m_s, transition_max_velocity_error_m_s, adapted_rules; then,
  /// not declared, offset.<rule>.comm, offset.<rule>.diff and offset.<rule>.updates for
  /// each adapted rule.
  std::vector<std::string> metric_names() const override;
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t seed) const override;

 private:
  int runs_;
};

/// The adaptation a run's record left; nullopt: not an adaptation run's record (or of other
/// centres).
std::optional<control::fuzzy::Adaptation> AdaptationOf(
    const EvaluationRecord& record, const control::fuzzy::MembershipCentres& centres);

/// Runs the runs not in hooks.recorded (the record's first, replayed, give the adaptation
/// the next starts from), reporting each to hooks.finished and hooks.progress, stopping
/// between runs when hooks.cancelled says so (stop_reason "cancelled"; else "completed").
/// The result's best is the last run; *adaptation receives the adaptation it left.
OptimiseResult RunAdaptationJob(const AdaptationJobSettings& settings, const OptimiseHooks& hooks,
                                control::fuzzy::Adaptation* adaptation);

}  // namespace kurmet::tuner
