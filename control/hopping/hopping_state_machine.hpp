// The hopping state machine of Sec. 3.2 (Fig. 3.1, Table 3.1) as a per-tick function of the
// host's observation: DROP, PRE_TD, HOLD, THRUST, PRE_LO, PRE_TOF, both legs as one. It only
// commands motor positions, through cubic-spline trajectories (App. B) that a new command
// cuts short. The thigh and shank motors share every state except where Table 3.1 splits
// them: each leaves HOLD after its own hold time (Table 5.1) and THRUST when its own link
// deflection falls below p % of its maximum. At every TOF the hop just made is reported
// (its height and velocity, and the safety flags of its ticks); its owner (the fuzzy hop,
// a training hop, the high jump) gives the thrust of the next hop before that hop's THRUST.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "control/controller.hpp"
#include "control/cubic_spline.hpp"
#include "control/hopping/flight_velocity.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/motor_current_monitor.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {

enum class HopState { kDrop, kPreTouchdown, kHold, kThrust, kPreLiftoff, kPreTof };
const char* HopStateName(HopState state);  // "DROP", "PRE_TD", ... as in Table 3.1

/// Thrust angles of one hop, motor side (Sec. 3.3: theta_thr,t and theta_thr,s).
struct HopThrust {
  double thigh_motor_rad = 0;
  double shank_motor_rad = 0;
};

/// One hop from TOF to TOF as the host measured it (Sec. 3.1).
struct HopOutcome {
  int index = 0;            // 1 for the first hop after the start
  double tof_t_s = 0;       // the ending TOF
  double height_m = 0;      // torso height at the ending TOF
  double velocity_m_s = 0;  // mean horizontal torso velocity from lift-off to that TOF
  double touchdown_t_s = 0;
  double liftoff_t_s = 0;
  HopThrust thrust;                // what the hop used
  double virtual_leg_rad = 0;      // its touchdown virtual leg angle
  double bottom_height_m = 0;      // the lowest torso height of the stance (bottom of flight)
  double peak_current_a = 0;       // of the PD's current command, the largest over the motors
  bool current_saturated = false;  // the PD asked for the amplifier's peak or more
  // An amplifier had used up its time at the peak (Table A.8's I^2 t, as the host estimates
  // it from the PD's current): it gives only its continuous current until it cools.
  bool current_folded_back = false;
  // A leg's two motor currents (the PD's, as the amplifiers deliver them) summed beyond what
  // its supply is sure to give at any speed (Table A.9: power over voltage).
  bool supply_limited = false;
  bool joint_limit_contact = false;  // a joint came within the margin of a Table A.6 limit
  // At lift-off the shank motor was not back on the safe side of the knee singularity
  // (Fig. 3.6): the shank motor's link-side position at or behind the thigh motor's.
  bool shank_unsafe_at_liftoff = false;
};

struct HopTick {
  // kFault: a fall (torso below the configured height), a hop that never reached its TOF,
  // a joint deep in its hard stop.
  ControlStatus status;
  std::optional<HopOutcome> completed;  // set at the tick of a TOF that ends a hop
};

class HoppingStateMachine {
 public:
  HoppingStateMachine(const StateMachineParameters& parameters, const HopSafetyParameters& safety,
                      const plant::PlantModel& model);

  /// The robot holds its start pose at a motionless (or, simulated, moving) TOF of this
  /// height and velocity: the "last hop" of the first PRE_TD (Sec. 3.2.1 footnote 2).
  void Start(const plant::MotorCommand& holding, double control_period_s, double start_height_m,
             double start_velocity_m_s);
  /// The thrust of the coming hop; must be set before its THRUST begins (at Start, and at the
  /// tick a hop is reported).
  void SetThrust(const HopThrust& thrust) {
    thrust_ = thrust;
    if (AwaitingThrust()) hop_.thrust = thrust;  // the touchdown recorded the one before
  }
  /// The state machine's values from the next TOF on: that TOF's PRE_TD and the hop after it
  /// use them (the high jump's recovery after its primary jump). Start goes back to the
  /// constructor's values; set this after it.
  void SetNextHopParameters(const StateMachineParameters& parameters) {
    next_parameters_ = parameters;
  }

  HopTick Update(const Observation& observation, plant::MotorCommand* command);

  /// The touchdown virtual leg angle Table 3.2 gives after a hop of this height and velocity.
  double VirtualLegAngle(double height_m, double velocity_m_s) const;
  /// The touchdown pose (link-side thigh and shank angles) for a virtual leg angle.
  ThighShank TouchdownPose(double virtual_leg_rad) const;

  HopState thigh_state() const { return state_[kThigh]; }
  HopState shank_state() const { return state_[kShank]; }
  int hops_completed() const { return hops_completed_; }
  /// The hop under way has touched down and neither joint has begun its THRUST: nothing
  /// so far depended on its thrust, and a SetThrust now still sets it.
  bool AwaitingThrust() const {
    return touched_down_ && state_[kThigh] == HopState::kHold && state_[kShank] == HopState::kHold;
  }
  /// The hop under way, as far as it has come (its flags and peak current so far).
  const HopOutcome& hop_under_way() const { return hop_; }

 private:
  static constexpr int kThigh = 0;
  static constexpr int kShank = 1;

  void Enter(int joint, HopState state, double t_s, const Observation& o);
  void MoveJoint(int joint, double target_link_rad, double duration_s, double t_s);
  void TrackSafety(const Observation& o, const plant::MotorCommand& command);
  /// A joint beyond a limit by more than safety.joint_limit_fault_rad: the fault's message.
  std::optional<std::string> JointLimitFault(const Observation& o) const;
  double LinkDeflection(int joint, const Observation& o) const;
  // The knee angle the motors aim the links at (link side, rad): the shank motor's angle less
  // the thigh motor's, each divided by the gear ratio, the lesser of the two legs. At or below
  // 0 the shank's spring pulls the knee into its singularity stop (Fig. 3.6).
  double KneeAngleAimedByMotors(const Observation& o) const;

  const StateMachineParameters initial_;  // the values a Start begins with
  StateMachineParameters p_;              // of the hop under way
  std::optional<StateMachineParameters> next_parameters_;
  const HopSafetyParameters safety_;
  const plant::PlantModel& model_;
  double period_s_ = 0.001;
  std::array<HopState, 2> state_{HopState::kDrop, HopState::kDrop};
  std::array<double, 2> state_start_s_{};
  std::array<double, 2> max_deflection_rad_{};
  std::array<CubicSpline, plant::kNumMotors> motor_ = {CubicSpline::Hold(0), CubicSpline::Hold(0),
                                                       CubicSpline::Hold(0), CubicSpline::Hold(0)};
  HopThrust thrust_;
  double virtual_leg_rad_ = 0;  // of the hop under way
  ThighShank pre_touchdown_link_rad_;
  HopOutcome hop_;  // the hop under way
  double hop_start_s_ = 0;
  int hops_completed_ = 0;
  bool touched_down_ = false;  // since Start
  bool in_flight_after_liftoff_ = false;
  FlightVelocity flight_velocity_;  // the flight under way, from its lift-off
  bool has_previous_ = false;
  double previous_yaw_rad_ = 0;
  MotorCurrentMonitor currents_;
};

}  // namespace kurmet::control
