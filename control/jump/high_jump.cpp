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
  const ThighShank pose = machine_.TouchdownPose(0.0);
  return plant::StartPose{jump_.launch_height_m, pose.thigh, pose.shank, 0.0};
}

void HighJumpController::Start(const plant::MotorCommand& holding, double control_period_s) {
  machine_.Start(holding, control_period_s, jump_.launch_height_m, 0.0);
  machine_.SetThrust(JumpThrust(jump_.primary));
  if (recovery_) machine_.SetNextHopParameters(recovery_machine_);
  jumps_.clear();
  hip_margin_rad_ = knee_margin_rad_ = std::numeric_limits<double>::infinity();
}

ControlStatus HighJumpController::Update(const Observation& o, plant::MotorCommand* command) {
  const auto& q = o.sensors.joint_angle_rad;
  hip_margin_rad_ =
      std::min(hip_margin_rad_, Margin(q[kLeftHip], limits_.hip_min_rad, limits_.hip_max_rad));
  knee_margin_rad_ =
      std::min(knee_margin_rad_, Margin(q[kLeftKnee], limits_.knee_min_rad, limits_.knee_max_rad));
  const HopTick tick = machine_.Update(o, command);
  if (tick.completed) {
    jumps_.push_back({*tick.completed, hip_margin_rad_, knee_margin_rad_});
    hip_margin_rad_ = knee_margin_rad_ = std::numeric_limits<double>::infinity();
    if (jumps_.size() == (recovery_ ? 2u : 1u)) return ControlStatus::Done();
    machine_.SetThrust(JumpThrust(jump_.recovery));
  }
  return tick.status;
}

}  // namespace kurmet::control
