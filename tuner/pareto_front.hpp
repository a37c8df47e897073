// A multi-objective run's objectives and the Pareto front of its evaluations
// (OptimiserSettings::extra_objectives, OptimiseResult::pareto_front). The first objective
// is always the problem's own; each further one is a metric the problem reports, by name:
// "peak_current_a" minimised, "-smallest_joint_margin_rad" (a leading '-') maximised. Here
// they are all minimised, a maximised metric as minus its value.
#pragma once

#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

/// An extra objective's allowed form: an optional '-', then a metric's name of 1 to
/// kMaxMetricName letters, digits, '_' or '.'.
inline constexpr std::size_t kMaxMetricName = 64;
bool IsObjectiveName(const std::string& objective);
/// The metric an extra objective names: objective without its '-'.
std::string ObjectiveMetric(const std::string& objective);

/// e's objectives, each to be minimised: e.objective, then for each extra objective its
/// metric's value (minus it for a '-' one), into *values. False, with why in *why (naming
/// the metric), when e failed, or a metric is not reported or not a finite number.
bool ObjectiveVector(const Evaluation& e, const std::vector<std::string>& extra_objectives,
                     std::vector<double>* values, std::string* why = nullptr);

/// a dominates b: no worse in every objective and better in one (all minimised; same size).
bool Dominates(const std::vector<double>& a, const std::vector<double>& b);

/// The indices (EvaluationRecord::index) of the non-dominated feasible evaluations of
/// history: those that ran (ok), satisfy every constraint (at or below 0, exactly) and have
/// every objective (ObjectiveVector), and that no other such evaluation dominates; of
/// evaluations with equal objectives, the earliest. In ascending first objective (then the
/// next objectives, then the index).
std::vector<int> ParetoFront(const std::vector<EvaluationRecord>& history,
                             const std::vector<std::string>& extra_objectives);

}  // namespace kurmet::tuner
