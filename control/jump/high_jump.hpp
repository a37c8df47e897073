// The high jump of Chapter 5 as a controller: one hopping state machine makes every hop of
// the sequence, each with its own values, set a hop ahead: the primary jump (Table 5.1),
// then (optionally) the recovery jump, after one of Sec. 5.3's three launches:
// - drop: released from a motionless TOF at the launch height, as the thesis dropped the
//   robot by hand;
// - ground: standing with the feet on the ground in the crouch pose, a moderate crouching
//   jump (the jump file's crouch values) brings the robot to about the launch height;
// - hopping: fuzzy-controlled hopping steers the TOF to the launch height at 0 m/s, then
//   the jumps, then (after a recovery) fuzzy hopping again at a height the rulebase covers.
// Every hop of the sequence is reported at its ending TOF with its role, the state
// machine's safety flags and the margins of the left leg's hip and knee to their Table A.6
// limits, from the potentiometers: at the bottom of flight and the smallest over the hop.
// A joint at a limit ends the sequence (a fault, motors holding): on a real robot that is a
// blow to the hard stops that the next hop would repeat.
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/hopping_state_machine.hpp"
#include "control/jump/jump_parameters.hpp"

namespace kurmet::control {

enum class JumpLaunch { kDrop, kGround, kHopping };
/// "drop", "ground", "hopping".
const char* JumpLaunchName(JumpLaunch launch);
std::optional<JumpLaunch> ParseJumpLaunch(std::string_view name);

/// What one hop of a jump sequence is for.
enum class JumpRole { kHop, kCrouch, kPrimary, kRecovery };
/// "hop" (fuzzy-controlled), "crouch", "primary", "recovery".
const char* JumpRoleName(JumpRole role);

/// Distances of the left leg's joints to their nearer Table A.6 limit (negative: beyond it).
struct JointMargins {
  double hip_rad = 0;
  double knee_rad = 0;
};

struct JumpRecord {
  JumpRole role = JumpRole::kPrimary;
  HopOutcome hop;          // TOF to TOF; hop.height_m is the TOF height the hop reached
  JointMargins at_bottom;  // at the bottom of flight (the lowest torso of the hop)
  JointMargins smallest;   // the smallest of each over the hop (lift-off's extension too)
};

struct HighJumpSettings {
  JumpLaunch launch = JumpLaunch::kDrop;
  bool primary = true;    // the primary jump
  bool recovery = false;  // the recovery jump, after the primary one if both
  // The hopping launch: fuzzy hops from a held start at hopping_height_m toward the launch
  // height at 0 m/s, the jumps at the TOF ending the last of them, then (after a recovery)
  // hops_after fuzzy hops toward hopping_height_m at 0 m/s.
  int hops_before = 8;
  int hops_after = 6;
  double hopping_height_m = 0.58;
};

/// The hops a sequence makes, in order.
std::vector<JumpRole> JumpPlan(const HighJumpSettings& settings);

class HighJumpController final : public Controller {
 public:
  /// rulebase, adaptation: the fuzzy hopping of the hopping launch (unused by the others;
  /// may then be null). Settings must make at least one hop (primary or recovery).
  HighJumpController(const HoppingParameters& hopping, const JumpParameters& jump,
                     const plant::PlantModel& model, const HighJumpSettings& settings,
                     const fuzzy::Rulebase* rulebase = nullptr,
                     const fuzzy::Adaptation* adaptation = nullptr);

  /// drop: held motionless at the launch height in the first jump's touchdown pose; ground:
  /// the feet on the ground in the crouch pose; hopping: as fuzzy hopping's held start.
  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;

  /// Every hop made, in order, each with its role.
  const std::vector<JumpRecord>& records() const { return records_; }
  /// The hop under way, as far as it has come (its role, margins and flags so far), while
  /// the plan is not done: what a fault cut short.
  std::optional<JumpRecord> under_way() const;

 private:
  /// The thrust of the hop of this role after a TOF of this height and velocity.
  HopThrust ThrustOf(JumpRole role, double height_m, double velocity_m_s);
  void ResetMargins();

  const HoppingParameters hopping_;
  const JumpParameters jump_;
  const HighJumpSettings settings_;
  const std::vector<JumpRole> plan_;
  const plant::PlantModel& model_;
  HoppingStateMachine machine_;
  std::unique_ptr<FuzzyHopPlanner> planner_;  // the hopping launch
  std::vector<JumpRecord> records_;
  JumpRecord current_;  // the hop under way: its margins
  double lowest_torso_m_ = 0;
};

}  // namespace kurmet::control
