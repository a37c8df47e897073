// Hop tuning (issue 11): Table 3.2's values of the hopping state machine (theta_defl, T_pr_td,
// T_hd, T_thr, p, theta_pr_lo, T_pr_lo, T_pr_tof) as a tuner problem, measured apart from
// any rulebase (a rulebase is trained for one state machine, so it is trained again for
// the tuned one). Each evaluation sweeps the common thrust over fixed levels; at each it
// hops in place (control/hopping/steady_hopping.hpp) and takes the last hops' mean height.
// A level is stable when every hop was made, each of the last hops lies within Sec. 4.4's
// steady bounds (its height within 1 cm of their mean, its velocity within 2.5 cm/s of the
// zero asked), and none of them touched a joint limit, left the shank unsafe at lift-off or
// folded an amplifier back. From the sweep:
//   efficiency: the common thrust that holds the reference height (interpolated between the
//     stable levels around it): the thrust a hop of that height takes, minimised;
//   range: the span of mean heights over the longest run of adjacent stable levels,
//     maximised.
// Either way the stable span must hold the reference height. The simulation is
// deterministic: the seed is unused.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/hopping/hopping_parameters.hpp"
#include "plant/plant_model.hpp"
#include "plant/simulated_robot.hpp"
#include "tuner/problem.hpp"

namespace kurmet::tuner {

enum class HopObjective { kEfficiency, kRange };
const char* HopObjectiveName(HopObjective objective);  // "efficiency", "range"

struct HopTuningSettings {
  std::shared_ptr<const plant::PlantModel> model;
  plant::IntegratorSettings integrator;
  control::HoppingParameters baseline;  // the start; everything not tuned is kept
  HopObjective objective = HopObjective::kEfficiency;
  double reference_height_m = 0.58;  // the middle of Table 3.3's h_o centres
  // The common thrust levels swept (motor rad, ascending): from a hop that barely lifts off
  // to beyond what a leg can take.
  std::vector<double> thrust_levels_motor_rad = {10, 20, 30, 40, 50, 60, 70, 80, 90};
  int hops_per_level = 12;
  int steady_hops = 6;  // the last hops of a level that are measured
  // Sec. 4.4's steady bounds, which each of them must keep.
  double steady_height_bound_m = 0.01;
  double steady_velocity_bound_m_s = 0.025;
};

/// What hopping at one thrust level measured.
struct HopLevel {
  double comm_motor_rad = 0;
  bool stable = false;
  std::string why_unstable;  // when not: the first reason found ("joint-limit contact", ...)
  double mean_height_m = 0;  // of the steady hops
  double mean_velocity_m_s = 0;
  double height_sd_m = 0;
  double velocity_sd_m_s = 0;
  double peak_current_a = 0;  // the PD's current command, the largest of the steady hops
};

/// A sweep's stable span: the longest run of adjacent stable levels (the first of equal
/// length), its lowest and highest mean heights, and the common thrust at the reference
/// height, linearly interpolated between the first two adjacent levels of the run whose
/// heights lie on either side of it (NaN when none do).
struct SweepSummary {
  int stable_levels = 0;
  double low_m = 0, high_m = 0;  // NaN without a stable level
  double span_m = 0;
  double thrust_at_reference_motor_rad = 0;
  int nearest = -1;  // the level of the run whose mean height is nearest the reference
};
SweepSummary SummariseSweep(const std::vector<HopLevel>& levels, double reference_height_m);

class HopTuningProblem final : public Problem {
 public:
  /// Throws std::invalid_argument: fewer than two thrust levels, levels not ascending,
  /// steady_hops not within [2, hops_per_level].
  explicit HopTuningProblem(HopTuningSettings settings);

  /// "touchdown_deflection_rad", "pre_touchdown_time_s", "hold_time_s", "thrust_time_s",
  /// "pre_liftoff_fraction", "pre_liftoff_angle_rad", "pre_liftoff_time_s", "pre_tof_time_s":
  /// the state_machine keys of configs/control/hopping.yaml (one value for both the thigh
  /// and the shank where the file has two, as Table 3.2 gives one).
  std::vector<std::string> parameter_names() const override;
  std::vector<double> lower() const override;
  std::vector<double> upper() const override;
  std::vector<double> start() const override;
  /// reference_outside_stable_range (how far the reference height lies outside the stable
  /// span, in units of steady_height_bound_m; negative inside; without a stable level the
  /// reference height in those units), stable_levels_short (2 minus the stable levels in
  /// the run).
  std::vector<std::string> constraint_names() const override;
  /// thrust_at_reference_motor_rad (NaN outside the span), stable_height_span_m,
  /// stable_height_low_m, stable_height_high_m, stable_levels, and of the stable level
  /// nearest the reference: height_sd_m, velocity_sd_m_s, peak_current_a.
  std::vector<std::string> metric_names() const override;
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t seed) const override;

  /// The thrust sweep at x, level by level (what Evaluate summarises). Empty when the
  /// evaluation's deadline passed.
  std::vector<HopLevel> Sweep(const std::vector<double>& x) const;

  /// The baseline with x's values in place.
  control::HoppingParameters ParametersAt(const std::vector<double>& x) const;
  /// The dotted keys of configs/control/hopping.yaml x sets, with their values: what the
  /// tuned file changes.
  std::vector<std::pair<std::string, double>> FileValuesAt(const std::vector<double>& x) const;

 private:
  const HopTuningSettings settings_;
};

}  // namespace kurmet::tuner
