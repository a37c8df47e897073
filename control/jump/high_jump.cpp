#include "control/jump/high_jump.hpp"

#include <algorithm>
#include <limits>

namespace kurmet::control {
namespace {

// The left leg's potentiometers (LinkDeflection's): hip, then knee.
constexpr int kLeftHip = 2;
constexpr int kLeftKnee = 3;

double Margin(double angle_rad, double lo_rad, double hi_rad) {
  return std::min(angle_rad - lo_rad, hi_rad - angle_rad);
}

}  // namespace

HighJumpController::HighJumpController(const HoppingParameters& hopping, const JumpParameters& jump,
                                       const plant::PlantModel& model, bool recovery)
    : jump_(jump),
      recovery_machine_(JumpStateMachine(hopping.state_machine, jump.recovery)),
      limits_(model.parameters.joint_limits),
      recovery_(recovery),
      machine_(JumpStateMachine(hopping.state_machine, jump.primary), hopping.safety, model) {}

plant::StartPose HighJumpController::start_pose() const {
  // The primary touchdown pose, from the vertical (not the machine's current values: after a
  // run those are the recovery's).
  const ThighShank& d = jump_.primary.touchdown_deflection_rad;
  return plant::StartPose{jump_.launch_height_m, -d.thigh, d.shank, 0.0};
}

void HighJumpController::Start(const plant::MotorCommand& holding, double control_period_s) {
  machine_.Start(holding, control_period_s, jump_.launch_height_m, 0.0);
  machine_.SetThrust(JumpThrust(jump_.primary));
  if (recovery_) machine_.SetNextHopParameters(recovery_machine_);
  jumps_.clear();
  ResetMargins();
}

void HighJumpController::ResetMargins() {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  current_ = JumpRecord{};
  current_.smallest = {kNone, kNone};
  lowest_torso_m_ = kNone;
}

ControlStatus HighJumpController::Update(const Observation& o, plant::MotorCommand* command) {
  const auto& q = o.sensors.joint_angle_rad;
  const JointMargins now{Margin(q[kLeftHip], limits_.hip_min_rad, limits_.hip_max_rad),
                         Margin(q[kLeftKnee], limits_.knee_min_rad, limits_.knee_max_rad)};
  current_.smallest.hip_rad = std::min(current_.smallest.hip_rad, now.hip_rad);
  current_.smallest.knee_rad = std::min(current_.smallest.knee_rad, now.knee_rad);
  if (o.torso.height_m < lowest_torso_m_) {
    lowest_torso_m_ = o.torso.height_m;
    current_.at_bottom = now;
  }
  const HopTick tick = machine_.Update(o, command);
  if (tick.completed) {
    current_.hop = *tick.completed;
    jumps_.push_back(current_);
    ResetMargins();
    if (jumps_.size() == (recovery_ ? 2u : 1u)) return ControlStatus::Done();
    machine_.SetThrust(JumpThrust(jump_.recovery));
  }
  return tick.status;
}

}  // namespace kurmet::control
