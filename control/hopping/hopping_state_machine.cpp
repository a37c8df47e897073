#include "control/hopping/hopping_state_machine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "plant/plant_dynamics.hpp"

namespace kurmet::control {
namespace {

// A phase boundary is met within this of its time (ticks fall on multiples of the period).
constexpr double kTimeEpsilon_s = 1e-9;

bool IsThighMotor(int a) {
  return a == plant::kRightThigh || a == plant::kLeftThigh;
}

}  // namespace

const char* HopStateName(HopState state) {
  switch (state) {
    case HopState::kDrop:
      return "DROP";
    case HopState::kPreTouchdown:
      return "PRE_TD";
    case HopState::kHold:
      return "HOLD";
    case HopState::kThrust:
      return "THRUST";
    case HopState::kPreLiftoff:
      return "PRE_LO";
    case HopState::kPreTof:
      return "PRE_TOF";
  }
  return "?";
}

HoppingStateMachine::HoppingStateMachine(const StateMachineParameters& parameters,
                                         const HopSafetyParameters& safety,
                                         const plant::PlantModel& model)
    : initial_(parameters), p_(parameters), safety_(safety), model_(model), currents_(model) {}

double HoppingStateMachine::VirtualLegAngle(double height_m, double velocity_m_s) const {
  const VirtualLegHeuristic& h = p_.virtual_leg;
  const double angle = velocity_m_s / h.velocity_scale_m_s * h.angle_scale_rad *
                       (1.0 - (height_m - h.height_ref_m) / h.height_scale_m);
  return std::clamp(angle, -h.max_angle_rad, h.max_angle_rad);
}

ThighShank HoppingStateMachine::TouchdownPose(double virtual_leg_rad) const {
  const double reference = p_.deflection_from_vertical ? 0.0 : virtual_leg_rad;
  return {reference - p_.touchdown_deflection_rad.thigh,
          reference + p_.touchdown_deflection_rad.shank};
}

void HoppingStateMachine::Start(const plant::MotorCommand& holding, double control_period_s,
                                double start_height_m, double start_velocity_m_s) {
  p_ = initial_;
  next_parameters_.reset();
  period_s_ = control_period_s;
  for (int a = 0; a < plant::kNumMotors; ++a) {
    motor_[a] = CubicSpline::Hold(holding.motor_setpoint_rad[a]);
  }
  currents_.Start(holding);
  state_ = {HopState::kDrop, HopState::kDrop};
  state_start_s_ = {0.0, 0.0};
  max_deflection_rad_ = {0.0, 0.0};
  hop_ = HopOutcome{};
  hop_.index = 1;
  hop_start_s_ = 0;
  hop_.bottom_height_m = start_height_m;
  hops_completed_ = 0;
  touched_down_ = false;
  in_flight_after_liftoff_ = false;
  has_previous_ = false;
  // The start is the TOF of a "last hop" of this height and velocity (Sec. 3.2.1).
  virtual_leg_rad_ = VirtualLegAngle(start_height_m, start_velocity_m_s);
}

void HoppingStateMachine::MoveJoint(int joint, double target_link_rad, double duration_s,
                                    double t_s) {
  const double n = model_.parameters.gearbox.ratio;
  for (int a = 0; a < plant::kNumMotors; ++a) {
    if (IsThighMotor(a) != (joint == kThigh)) continue;
    motor_[a] = CubicSpline(t_s, motor_[a].Position(t_s), motor_[a].Rate(t_s), n * target_link_rad,
                            duration_s);
  }
}

double HoppingStateMachine::LinkDeflection(int joint, const Observation& o) const {
  // The left leg is monitored (Sec. 3.2.1); its link angles from the potentiometers.
  const double thigh = o.sensors.joint_angle_rad[2];
  const double link = joint == kThigh ? thigh : thigh + o.sensors.joint_angle_rad[3];
  const double reference = p_.deflection_from_vertical ? 0.0 : virtual_leg_rad_;
  return std::abs(link - reference);
}

double HoppingStateMachine::KneeAngleAimedByMotors(const Observation& o) const {
  const double n = model_.parameters.gearbox.ratio;
  const auto& m = o.sensors.motor_angle_rad;
  return std::min(m[plant::kLeftShank] / n - m[plant::kLeftThigh] / n,
                  m[plant::kRightShank] / n - m[plant::kRightThigh] / n);
}

void HoppingStateMachine::Enter(int joint, HopState state, double t_s, const Observation& o) {
  state_[joint] = state;
  state_start_s_[joint] = t_s;
  const StateMachineParameters& p = p_;
  switch (state) {
    case HopState::kDrop:
      break;
    case HopState::kPreTouchdown: {
      const ThighShank pose = TouchdownPose(virtual_leg_rad_);
      pre_touchdown_link_rad_ = pose;
      MoveJoint(joint, joint == kThigh ? pose.thigh : pose.shank, p.pre_touchdown_time_s, t_s);
      break;
    }
    case HopState::kHold:
      // The motors hold where their trajectories are (the touchdown pose, Table 3.1).
      for (int a = 0; a < plant::kNumMotors; ++a) {
        if (IsThighMotor(a) != (joint == kThigh)) continue;
        motor_[a] = CubicSpline::Hold(motor_[a].Position(t_s));
      }
      max_deflection_rad_[joint] = LinkDeflection(joint, o);
      break;
    case HopState::kThrust: {
      // From the measured motor positions, thigh motors positive and shank motors negative
      // (Table 3.1): along each USEA's direction of loading.
      const double thrust = joint == kThigh ? thrust_.thigh_motor_rad : thrust_.shank_motor_rad;
      for (int a = 0; a < plant::kNumMotors; ++a) {
        if (IsThighMotor(a) != (joint == kThigh)) continue;
        motor_[a] = CubicSpline(t_s, motor_[a].Position(t_s), motor_[a].Rate(t_s),
                                o.sensors.motor_angle_rad[a] + plant::kUseaDirection[a] * thrust,
                                p.thrust_time_s);
      }
      break;
    }
    case HopState::kPreLiftoff:
      MoveJoint(joint,
                joint == kThigh ? -p.pre_liftoff_angle_rad
                                : p.pre_liftoff_shank_factor * p.pre_liftoff_angle_rad,
                p.pre_liftoff_time_s, t_s);
      break;
    case HopState::kPreTof:
      // The last touchdown pose, as the early start of the next one (Fig. 3.8(b)).
      MoveJoint(joint,
                joint == kThigh ? pre_touchdown_link_rad_.thigh : pre_touchdown_link_rad_.shank,
                p.pre_tof_time_s, t_s);
      break;
  }
}

void HoppingStateMachine::TrackSafety(const Observation& o, const plant::MotorCommand& command) {
  const plant::PlantParameters& pp = model_.parameters;
  const MotorCurrents currents = currents_.Update(o.sensors.motor_angle_rad, command, period_s_);
  hop_.peak_current_a = std::max(hop_.peak_current_a, currents.peak_command_a);
  hop_.current_saturated = hop_.current_saturated || currents.saturated;
  hop_.current_folded_back = hop_.current_folded_back || currents.folded_back;
  hop_.supply_limited = hop_.supply_limited || currents.supply_limited;
  hop_.bottom_height_m = std::min(hop_.bottom_height_m, o.torso.height_m);
  const auto& lim = pp.joint_limits;
  const double m = safety_.joint_limit_margin_rad;
  for (int leg = 0; leg < plant::kNumLegs; ++leg) {
    const double hip = o.sensors.joint_angle_rad[2 * leg];
    const double knee = o.sensors.joint_angle_rad[2 * leg + 1];
    if (hip <= lim.hip_min_rad + m || hip >= lim.hip_max_rad - m || knee <= lim.knee_min_rad + m ||
        knee >= lim.knee_max_rad - m) {
      hop_.joint_limit_contact = true;
    }
  }
  has_previous_ = true;
}

std::optional<std::string> HoppingStateMachine::JointLimitFault(const Observation& o) const {
  const auto& lim = model_.parameters.joint_limits;
  const double depth = safety_.joint_limit_fault_rad;
  for (int leg = 0; leg < plant::kNumLegs; ++leg) {
    for (const bool knee : {false, true}) {
      const double angle = o.sensors.joint_angle_rad[2 * leg + (knee ? 1 : 0)];
      const double lo = knee ? lim.knee_min_rad : lim.hip_min_rad;
      const double hi = knee ? lim.knee_max_rad : lim.hip_max_rad;
      if (angle >= lo - depth && angle <= hi + depth) continue;
      std::ostringstream s;
      s << "joint limit: the " << (leg == plant::kLeftLeg ? "left " : "right ")
        << (knee ? "knee" : "hip") << " is at " << angle << " rad, beyond its limit "
        << (angle < lo ? lo : hi) << " rad by more than safety.joint_limit_fault_rad " << depth
        << " rad (hop " << hop_.index << ", " << HopStateName(state_[kThigh]) << ")";
      return s.str();
    }
  }
  return std::nullopt;
}

HopTick HoppingStateMachine::Update(const Observation& o, plant::MotorCommand* command) {
  HopTick tick;
  const double t = o.t_s;
  const StateMachineParameters& p = p_;
  if (o.torso.height_m < safety_.fall_torso_height_m) {
    std::ostringstream s;
    s << "fall: the torso is at " << o.torso.height_m << " m, below safety.fall_torso_height_m "
      << safety_.fall_torso_height_m << " m (hop " << hop_.index << ", "
      << HopStateName(state_[kThigh]) << ")";
    tick.status = ControlStatus::Fault(s.str());
    return tick;
  }
  if (t - hop_start_s_ > safety_.max_hop_time_s) {
    std::ostringstream s;
    s << "hop " << hop_.index << " has not reached its TOF within safety.max_hop_time_s "
      << safety_.max_hop_time_s << " s (" << HopStateName(state_[kThigh]) << ")";
    tick.status = ControlStatus::Fault(s.str());
    return tick;
  }
  if (const std::optional<std::string> blow = JointLimitFault(o)) {
    tick.status = ControlStatus::Fault(*blow);
    return tick;
  }
  const double n = model_.parameters.gearbox.ratio;
  const auto both = [&](HopState s) {
    Enter(kThigh, s, t, o);
    Enter(kShank, s, t, o);
  };
  const auto either_in = [&](HopState s) { return state_[kThigh] == s || state_[kShank] == s; };
  const auto both_in = [&](HopState s) { return state_[kThigh] == s && state_[kShank] == s; };

  // The horizontal velocity of the flight from lift-off: the yaw encoder differenced tick by
  // tick, each difference a horizontal displacement (Eq. C.2).
  const double yaw = o.sensors.boom_yaw_rad;
  if (in_flight_after_liftoff_ && has_previous_) {
    const double elevation = o.sensors.boom_pitch_rad - std::numbers::pi / 2;
    flight_velocity_.AddTick(
        plant::TorsoHorizontalVelocity(model_, elevation, (yaw - previous_yaw_rad_) / period_s_),
        period_s_);
  }
  previous_yaw_rad_ = yaw;

  using Kind = HopEvent::Kind;
  // A robot started standing has no flight to end: its first tick with the feet on the
  // ground is the touchdown (a drop's first such tick is the detector's touchdown anyway).
  const bool touchdown =
      (o.event && o.event->kind == Kind::kTouchdown) || (!touched_down_ && o.torso.feet_on_ground);
  const bool liftoff = o.event && o.event->kind == Kind::kLiftoff;
  const bool tof = o.event && o.event->kind == Kind::kTof;

  if (both_in(HopState::kDrop) && o.torso.vertical_velocity_m_s < 0) both(HopState::kPreTouchdown);
  if (touchdown && (either_in(HopState::kPreTouchdown) || either_in(HopState::kPreTof) ||
                    either_in(HopState::kDrop))) {
    hop_.touchdown_t_s = t;
    touched_down_ = true;
    hop_.virtual_leg_rad = virtual_leg_rad_;
    hop_.thrust = thrust_;
    both(HopState::kHold);
  }
  for (int j : {kThigh, kShank}) {
    const double hold = j == kThigh ? p.hold_time_s.thigh : p.hold_time_s.shank;
    if (state_[j] == HopState::kHold && t - state_start_s_[j] >= hold - kTimeEpsilon_s) {
      Enter(j, HopState::kThrust, t, o);
    }
    if (state_[j] == HopState::kHold || state_[j] == HopState::kThrust) {
      const double deflection = LinkDeflection(j, o);
      max_deflection_rad_[j] = std::max(max_deflection_rad_[j], deflection);
      if (state_[j] == HopState::kThrust &&
          deflection < p.pre_liftoff_fraction * max_deflection_rad_[j]) {
        Enter(j, HopState::kPreLiftoff, t, o);
      }
    }
  }
  // A thigh motor left at its thrust aims the shank's spring past the singularity: in fast
  // forward hops the shank leaves THRUST first and the thigh's p-trigger comes a few ms
  // before lift-off, too late for the knee to be back on the safe side (Fig. 3.6). So the
  // thigh leaves, whichever comes first:
  // - at the latest pre_liftoff_thigh_max_lag_s after the shank;
  // - after a deep thrust, which leaves the knee the motors aim at (measured, link side)
  //   further past straight than the two motors close within the lag, once both, each taken
  //   to close the gap at pre_liftoff_assumed_motor_rate_rad_s, could no longer have the knee
  //   straight pre_liftoff_knee_straight_by_s after the shank left.
  // Both are timed from the thigh's own THRUST if that began later (a thigh held longer than
  // the shank still thrusts); the largest value of either turns it off.
  if (state_[kThigh] == HopState::kThrust && state_[kShank] == HopState::kPreLiftoff) {
    const double since_s = t - std::max(state_start_s_[kShank], state_start_s_[kThigh]);
    const bool lag_over = p.pre_liftoff_thigh_max_lag_s < kPreLiftoffThighMaxLagRange_s.max &&
                          since_s >= p.pre_liftoff_thigh_max_lag_s - kTimeEpsilon_s;
    const double gap_rad = -KneeAngleAimedByMotors(o);
    const bool gap_too_wide =
        p.pre_liftoff_knee_straight_by_s < kPreLiftoffKneeStraightByRange_s.max && gap_rad > 0 &&
        since_s + gap_rad / (2 * p.pre_liftoff_assumed_motor_rate_rad_s) >=
            p.pre_liftoff_knee_straight_by_s - kTimeEpsilon_s;
    if (lag_over || gap_too_wide) Enter(kThigh, HopState::kPreLiftoff, t, o);
  }
  if (liftoff && (either_in(HopState::kHold) || either_in(HopState::kThrust) ||
                  either_in(HopState::kPreLiftoff))) {
    // A joint still thrusting at lift-off goes to PRE_LO at once (Fig. 3.6).
    for (int j : {kThigh, kShank}) {
      if (state_[j] != HopState::kPreLiftoff) Enter(j, HopState::kPreLiftoff, t, o);
    }
    hop_.liftoff_t_s = t;
    hop_.shank_unsafe_at_liftoff = KneeAngleAimedByMotors(o) <= 0.0;
    in_flight_after_liftoff_ = true;
    flight_velocity_.Start();
  }
  if (both_in(HopState::kPreLiftoff) && in_flight_after_liftoff_ && !o.torso.feet_on_ground) {
    bool all_zero = true;
    for (int leg = 0; leg < plant::kNumLegs; ++leg) {
      const double thigh = o.sensors.joint_angle_rad[2 * leg];
      const double shank = thigh + o.sensors.joint_angle_rad[2 * leg + 1];
      const double thigh_motor = o.sensors.motor_angle_rad[2 * leg] / n;
      const double shank_motor = o.sensors.motor_angle_rad[2 * leg + 1] / n;
      all_zero = all_zero && std::abs(thigh_motor - thigh) < p.zero_usea_deflection_rad &&
                 std::abs(shank_motor - shank) < p.zero_usea_deflection_rad;
    }
    if (all_zero) both(HopState::kPreTof);
  }
  if (tof && in_flight_after_liftoff_) {
    hop_.tof_t_s = o.event->t_s;
    hop_.height_m = o.event->torso_height_m;
    hop_.velocity_m_s = p.hop_velocity_least_squares ? flight_velocity_.LeastSquaresSlope()
                                                     : flight_velocity_.EndpointMean();
    tick.completed = hop_;
    ++hops_completed_;
    if (next_parameters_) {
      p_ = *next_parameters_;
      next_parameters_.reset();
    }
    virtual_leg_rad_ = VirtualLegAngle(hop_.height_m, hop_.velocity_m_s);
    hop_ = HopOutcome{};
    hop_.index = hops_completed_ + 1;
    hop_start_s_ = t;
    hop_.bottom_height_m = o.torso.height_m;
    in_flight_after_liftoff_ = false;
    both(HopState::kPreTouchdown);
  }

  // Never a setpoint outside what the joints allow: the thigh motor within the hip's range,
  // the shank motor within the hip's plus the knee's (Table A.6), link side.
  const auto& lim = model_.parameters.joint_limits;
  for (int a = 0; a < plant::kNumMotors; ++a) {
    const double lo = IsThighMotor(a) ? lim.hip_min_rad : lim.hip_min_rad + lim.knee_min_rad;
    const double hi = IsThighMotor(a) ? lim.hip_max_rad : lim.hip_max_rad + lim.knee_max_rad;
    command->motor_setpoint_rad[a] = std::clamp(motor_[a].Position(t + period_s_), n * lo, n * hi);
  }
  TrackSafety(o, *command);
  tick.status = ControlStatus::Running();
  return tick;
}

}  // namespace kurmet::control
