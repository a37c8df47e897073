// The jump sequence kind: the high jump of Chapter 5 (HighJumpController) through the one
// service path. The spec names the launch (drop, ground, hopping), which jumps to make, the
// jump parameters as YAML text (empty: the shipped configs/jump/table-5-1.yaml; `jump
// --params FILE` gives a file of the same format, e.g. one the tuner wrote), and for the
// hopping launch the rulebase and the hops around the jumps. Each hop is streamed as a
// step record when it ends; the result gives the jumps' heights, the largest current, the
// smallest joint margins and which safety limits were touched, and every step.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/jump/high_jump.hpp"
#include "control/jump/jump_parameters.hpp"
#include "control/sequence_kind.hpp"

namespace kurmet::control {

struct JumpSpec final : SequenceSpec {
  std::string launch = "drop";  // JumpLaunchName: drop, ground, hopping
  bool primary = false;         // at least one of the two jumps
  bool recovery = false;
  std::string params_yaml;    // the jump parameters; empty: the shipped Table 5.1 file
  std::string rulebase_json;  // the hopping launch's; empty: the shipped rulebase
  int hops_before = HighJumpSettings{}.hops_before;
  int hops_after = HighJumpSettings{}.hops_after;
  double hopping_height_m = HighJumpSettings{}.hopping_height_m;

  std::vector<SpecField> Fields() override;
  /// Loads the hopping configuration, the jump parameters and (hopping launch) the rulebase.
  std::vector<std::string> Prepare(const SequenceEnvironment& environment) override;
  /// The launch one of its words, a jump asked for, the hop counts and the hopping height
  /// within range (the heights within the rulebase's for the hopping launch).
  std::vector<std::string> Check(const plant::PlantModel& model) const override;
  std::unique_ptr<SequenceController> MakeController() const override;
  /// safety.max_hop_time_s per hop of the sequence.
  double max_robot_time_s() const override;

  HighJumpSettings Settings() const;

  struct Prepared {
    const plant::PlantModel* model = nullptr;
    HoppingParameters hopping;
    JumpParameters jump;
    std::shared_ptr<const fuzzy::Rulebase> rulebase;      // the hopping launch
    std::shared_ptr<const fuzzy::Adaptation> adaptation;  // none: the rulebase's centres
    std::vector<std::string> problems;
  };
  std::shared_ptr<const Prepared> prepared;
};

/// The fields of a step record, named as in the proto's JumpStep.
std::vector<ResultField> JumpStepFields(int index, const JumpRecord& record);

class JumpSequenceController final : public SequenceController {
 public:
  /// spec: prepared and checked (an unprepared one makes a controller that only names its
  /// result fields).
  explicit JumpSequenceController(const JumpSpec& spec);

  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;
  /// primary_height_m and recovery_tof_height_m (NaN: not made), the TOF the first jump
  /// started from, the jumps' largest current and smallest margins (NaN: no jump), the
  /// safety flags of any jump (a jump a fault cut short counts, as far as it came), and
  /// every step.
  std::vector<ResultField> Result() const override;
  std::vector<std::vector<ResultField>> TakeSteps() override;
  std::vector<ResultField> StepFields() const override { return JumpStepFields(0, {}); }

 private:
  std::unique_ptr<HighJumpController> jump_;
  double held_height_m_ = 0;
  std::size_t steps_taken_ = 0;
};

}  // namespace kurmet::control
