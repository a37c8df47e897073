#include "control/jump/high_jump.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plant/held_pose.hpp"

namespace kurmet::control {
namespace {

// The left leg's potentiometers (LinkDeflection's): hip, then knee.
constexpr int kLeftHip = 2;
constexpr int kLeftKnee = 3;

double Margin(double angle_rad, double lo_rad, double hi_rad) {
  return std::min(angle_rad - lo_rad, hi_rad - angle_rad);
}

// The state machine's values of a hop of this role.
StateMachineParameters RoleParameters(const HoppingParameters& hopping, const JumpParameters& jump,
                                      JumpRole role) {
  switch (role) {
    case JumpRole::kHop:
      return hopping.state_machine;
    case JumpRole::kCrouch:
      return JumpStateMachine(hopping.state_machine, jump.all_jumps, jump.crouch);
    case JumpRole::kPrimary:
      return JumpStateMachine(hopping.state_machine, jump.all_jumps, jump.primary);
    case JumpRole::kRecovery:
      break;
  }
  return JumpStateMachine(hopping.state_machine, jump.all_jumps, jump.recovery);
}

const std::vector<JumpRole>& NonEmpty(const std::vector<JumpRole>& plan) {
  if (plan.empty()) {
    throw std::invalid_argument("a high jump makes the primary jump, the recovery jump or both");
  }
  return plan;
}

FuzzyHopSettings HoppingLaunchProfile(const HighJumpSettings& s, const JumpParameters& jump) {
  FuzzyHopSettings f;
  f.start_height_m = s.hopping_height_m;
  f.profile.segments.push_back({s.hops_before, jump.launch_height_m, 0.0});
  if (s.recovery && s.hops_after > 0) {
    f.profile.segments.push_back({s.hops_after, s.hopping_height_m, 0.0});
  }
  return f;
}

}  // namespace

const char* JumpLaunchName(JumpLaunch launch) {
  switch (launch) {
    case JumpLaunch::kDrop:
      return "drop";
    case JumpLaunch::kGround:
      return "ground";
    case JumpLaunch::kHopping:
      return "hopping";
  }
  return "?";
}

std::optional<JumpLaunch> ParseJumpLaunch(std::string_view name) {
  for (JumpLaunch l : {JumpLaunch::kDrop, JumpLaunch::kGround, JumpLaunch::kHopping}) {
    if (name == JumpLaunchName(l)) return l;
  }
  return std::nullopt;
}

const char* JumpRoleName(JumpRole role) {
  switch (role) {
    case JumpRole::kHop:
      return "hop";
    case JumpRole::kCrouch:
      return "crouch";
    case JumpRole::kPrimary:
      return "primary";
    case JumpRole::kRecovery:
      return "recovery";
  }
  return "?";
}

std::vector<JumpRole> JumpPlan(const HighJumpSettings& s) {
  std::vector<JumpRole> plan;
  if (s.launch == JumpLaunch::kGround) plan.push_back(JumpRole::kCrouch);
  const auto count = [](int hops) { return static_cast<std::size_t>(std::max(0, hops)); };
  if (s.launch == JumpLaunch::kHopping) {
    plan.insert(plan.end(), count(s.hops_before), JumpRole::kHop);
  }
  if (s.primary) plan.push_back(JumpRole::kPrimary);
  if (s.recovery) plan.push_back(JumpRole::kRecovery);
  // Back to hopping only after a recovery: the primary jump's TOF lies above the rulebase.
  if (s.launch == JumpLaunch::kHopping && s.recovery) {
    plan.insert(plan.end(), count(s.hops_after), JumpRole::kHop);
  }
  if (!s.primary && !s.recovery) plan.clear();
  return plan;
}

HighJumpController::HighJumpController(const HoppingParameters& hopping, const JumpParameters& jump,
                                       const plant::PlantModel& model,
                                       const HighJumpSettings& settings,
                                       const fuzzy::Rulebase* rulebase,
                                       const fuzzy::Adaptation* adaptation)
    : hopping_(hopping),
      jump_(jump),
      settings_(settings),
      plan_(NonEmpty(JumpPlan(settings))),
      model_(model),
      machine_(RoleParameters(hopping, jump, plan_.front()), hopping.safety, model) {
  if (settings.launch == JumpLaunch::kHopping) {
    if (!rulebase || !adaptation) {
      throw std::invalid_argument("the hopping launch needs a rulebase and an adaptation");
    }
    planner_ = std::make_unique<FuzzyHopPlanner>(hopping_, *rulebase, *adaptation,
                                                 HoppingLaunchProfile(settings, jump));
  }
}

std::optional<JumpRecord> HighJumpController::under_way() const {
  if (records_.size() >= plan_.size()) return std::nullopt;
  JumpRecord r = current_;
  r.role = plan_[records_.size()];
  r.hop = machine_.hop_under_way();
  return r;
}

HopThrust HighJumpController::ThrustOf(JumpRole role, double height_m, double velocity_m_s) {
  switch (role) {
    case JumpRole::kHop:
      return planner_->PlanNextHop(height_m, velocity_m_s);
    case JumpRole::kCrouch:
      return JumpThrust(jump_.crouch);
    case JumpRole::kPrimary:
      return JumpThrust(jump_.primary);
    case JumpRole::kRecovery:
      break;
  }
  return JumpThrust(jump_.recovery);
}

plant::StartPose HighJumpController::start_pose() const {
  // The first hop's touchdown pose at a motionless start (a zero virtual leg angle), from its
  // own values: after a run the machine holds the last hop's.
  const ThighShank& d = RoleParameters(hopping_, jump_, plan_.front()).touchdown_deflection_rad;
  switch (settings_.launch) {
    case JumpLaunch::kDrop:
      return plant::StartPose{jump_.launch_height_m, -d.thigh, d.shank, 0.0};
    case JumpLaunch::kGround: {
      // The crouch pose with the lowest foot point on the ground: the torso's height moves
      // the feet by as much (to within the boom's arc), so a few corrections converge.
      plant::StartPose pose{jump_.launch_height_m, -d.thigh, d.shank, 0.0};
      constexpr double kOnTheGround_m = 1e-9;
      for (int i = 0; i < 10; ++i) {
        const double lowest = plant::LowestFootPointHeight(model_, pose);
        if (std::abs(lowest) < kOnTheGround_m) break;
        pose.torso_height_m -= lowest;
      }
      return pose;
    }
    case JumpLaunch::kHopping:
      break;
  }
  return plant::StartPose{settings_.hopping_height_m, -d.thigh, d.shank, 0.0};
}

void HighJumpController::Start(const plant::MotorCommand& holding, double control_period_s) {
  const plant::StartPose pose = start_pose();
  machine_.Start(holding, control_period_s, pose.torso_height_m, 0.0);
  if (planner_) planner_->Reset();
  machine_.SetThrust(ThrustOf(plan_.front(), pose.torso_height_m, 0.0));
  if (plan_.size() > 1) machine_.SetNextHopParameters(RoleParameters(hopping_, jump_, plan_[1]));
  records_.clear();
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
  const plant::JointLimitParameters& limits = model_.parameters.joint_limits;
  const JointMargins now{Margin(q[kLeftHip], limits.hip_min_rad, limits.hip_max_rad),
                         Margin(q[kLeftKnee], limits.knee_min_rad, limits.knee_max_rad)};
  current_.smallest.hip_rad = std::min(current_.smallest.hip_rad, now.hip_rad);
  current_.smallest.knee_rad = std::min(current_.smallest.knee_rad, now.knee_rad);
  if (o.torso.height_m < lowest_torso_m_) {
    lowest_torso_m_ = o.torso.height_m;
    current_.at_bottom = now;
  }
  const HopTick tick = machine_.Update(o, command);
  if (tick.status.state == ControlStatus::State::kFault) return tick.status;
  if (tick.completed) {
    const std::size_t done = records_.size();  // the index of the hop that ended
    current_.role = plan_[done];
    current_.hop = *tick.completed;
    records_.push_back(current_);
    ResetMargins();
    if (records_.back().role == JumpRole::kHop) planner_->CompleteHop(*tick.completed);
    if (records_.size() == plan_.size()) return ControlStatus::Done();
    machine_.SetThrust(
        ThrustOf(plan_[done + 1], tick.completed->height_m, tick.completed->velocity_m_s));
    if (done + 2 < plan_.size())
      machine_.SetNextHopParameters(RoleParameters(hopping_, jump_, plan_[done + 2]));
  }
  return tick.status;
}

}  // namespace kurmet::control
