// Jump tuning (issue 11): the high jump's primary and recovery values (Table 5.1's, 8 each;
// and the crouch's with the ground launch) as a tuner problem. Each evaluation jumps from
// each of its launches (the drop launch by default) on an in-process simulated robot of the
// given plant, through the one runner, and minimises minus the lowest primary jump's TOF
// height subject to, from every launch: every joint at least
// safety.joint_limit_margin_rad inside its limits over both jumps (no joint-limit contact),
// the shank back on the safe side of the singularity at both lift-offs, no amplifier folded
// back, and the TOF after the recovery inside the hopping range. The simulation is
// deterministic: the seed is unused.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/jump/high_jump.hpp"
#include "control/jump/jump_parameters.hpp"
#include "plant/plant_model.hpp"
#include "plant/simulated_robot.hpp"
#include "tuner/problem.hpp"

namespace kurmet::tuner {

struct JumpTuningSettings {
  std::shared_ptr<const plant::PlantModel> model;
  plant::IntegratorSettings integrator;
  control::HoppingParameters hopping;
  control::JumpParameters baseline;  // the start; its crouch and launch height are kept
  double min_recovery_tof_m = 0.54;  // the hopping range the recovery lands in
  double max_recovery_tof_m = 0.62;
  // The launches each evaluation jumps from, each a whole sequence, once each: the objective
  // is minus the lowest primary TOF of them, each constraint the worst of them. The ground
  // launch adds its crouch phase's 8 values to the 16 tuned.
  std::vector<control::JumpLaunch> launches = {control::JumpLaunch::kDrop};
  // The hopping launch's fuzzy hopping (required when it is among the launches; read only).
  std::shared_ptr<const control::fuzzy::Rulebase> rulebase;
  std::shared_ptr<const control::fuzzy::Adaptation> adaptation;
};

class JumpTuningProblem final : public Problem {
 public:
  /// Throws std::invalid_argument: no launch, one twice, the hopping launch without a
  /// rulebase and adaptation.
  explicit JumpTuningProblem(JumpTuningSettings settings);

  std::vector<std::string> parameter_names() const override;  // "primary.thrust_time_s", ...
  std::vector<double> lower() const override;
  std::vector<double> upper() const override;
  std::vector<double> start() const override;  // the baseline's values
  std::vector<std::string> constraint_names() const override;
  /// primary_height_m (the lowest of the launches'), recovery_tof_height_m (that launch's),
  /// peak_current_a (the largest jump's), smallest_joint_margin_rad (the left hip's and
  /// knee's over both jumps of every launch); with several launches, also
  /// primary_height_m.<launch> and recovery_tof_height_m.<launch> for each.
  std::vector<std::string> metric_names() const override;
  Evaluation Evaluate(const std::vector<double>& x, std::uint64_t seed) const override;

  /// The baseline with x's values in place.
  control::JumpParameters ParametersAt(const std::vector<double>& x) const;

 private:
  const JumpTuningSettings settings_;
};

}  // namespace kurmet::tuner
