// The high jump of Chapter 5 as a controller: the hopping state machine run with Table 5.1's
// primary-jump values for one hop, then (optionally) with the recovery-jump values for one
// more, released from a motionless TOF at the launch height as the thesis dropped the robot
// by hand (Sec. 5.3's "drop" launch). Each jump is reported at its ending TOF with the
// state machine's safety flags and the margins of the left leg's hip and knee to their
// Table A.6 limits, from the potentiometers: at the bottom of flight and the smallest over the
// jump.
#pragma once

#include <optional>
#include <vector>

#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/hopping_state_machine.hpp"
#include "control/jump/jump_parameters.hpp"

namespace kurmet::control {

/// Distances of the left leg's joints to their nearer Table A.6 limit (negative: beyond it).
struct JointMargins {
  double hip_rad = 0;
  double knee_rad = 0;
};

struct JumpRecord {
  HopOutcome hop;          // TOF to TOF; hop.height_m is the TOF height the jump reached
  JointMargins at_bottom;  // at the bottom of flight (the lowest torso of the jump)
  JointMargins smallest;   // the smallest of each over the jump (lift-off's extension too)
};

class HighJumpController final : public Controller {
 public:
  /// recovery: the recovery jump follows the primary one (the sequence ends at its TOF);
  /// otherwise the sequence ends at the primary jump's TOF.
  HighJumpController(const HoppingParameters& hopping, const JumpParameters& jump,
                     const plant::PlantModel& model, bool recovery);

  /// Held motionless at the launch height, the legs in the primary jump's touchdown pose.
  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;

  /// The jumps made: the primary, then the recovery.
  const std::vector<JumpRecord>& jumps() const { return jumps_; }

 private:
  void ResetMargins();

  const JumpParameters jump_;
  const StateMachineParameters recovery_machine_;
  const plant::JointLimitParameters limits_;
  const bool recovery_;
  HoppingStateMachine machine_;
  std::vector<JumpRecord> jumps_;
  JumpRecord current_;  // the jump under way: its margins
  double lowest_torso_m_ = 0;
};

}  // namespace kurmet::control
