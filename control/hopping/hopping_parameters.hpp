// The parameters of fuzzy-controlled hopping (configs/control/hopping.yaml): the hopping state
// machine of Sec. 3.2 (Tables 3.1-3.2), the safety limits it checks every tick, the rate limit
// of the fuzzy reference (Sec. 4.3), the on-line adaptation gains (Sec. 3.6) and the training
// settings (Sec. 3.5, Table 3.4). Every value the thesis left open is here with its reason.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "plant/parameter_range.hpp"

namespace kurmet::control {

/// The allowed ranges of the state machine's phase times and touchdown deflections (link
/// side), for hopping and the high jump alike.
inline constexpr plant::Range kPhaseTimeRange_s{0.0, 2.0};
inline constexpr plant::Range kTouchdownDeflectionRange_rad{0.0, 1.2};
inline constexpr plant::Range kPreTouchdownTimeRange_s{0.001, 2.0};
inline constexpr plant::Range kPreLiftoffFractionRange{0.0, 1.0};
inline constexpr plant::Range kPreLiftoffAngleRange_rad{0.0, 1.0};
inline constexpr plant::Range kPreLiftoffThighMaxLagRange_s{0.0, 2.0};
inline constexpr plant::Range kPreLiftoffKneeStraightByRange_s{0.0, 2.0};
inline constexpr plant::Range kPreLiftoffAssumedMotorRateRange_rad_s{0.1, 1000.0};
inline constexpr plant::Range kPreTofTimeRange_s{0.001, 5.0};
inline constexpr plant::Range kZeroUseaDeflectionRange_rad{0.001, 0.5};

/// A value given separately for the thigh and the shank (Table 5.1 does so; hopping uses one).
struct ThighShank {
  double thigh = 0;
  double shank = 0;
};

/// theta_vl = (v / velocity_scale) * angle_scale * (1 - (h - height_ref) / height_scale),
/// Table 3.2's heuristic under the reading of docs/CONTROL.md, clamped to +-max_angle.
struct VirtualLegHeuristic {
  double angle_scale_rad = 0.12;
  double velocity_scale_m_s = 0.8;
  double height_ref_m = 0.58;
  double height_scale_m = 0.08;
  double max_angle_rad = 0.3;
};

/// The hopping state machine (Tables 3.1-3.2); the high jump runs the same machine with the
/// values of Table 5.1.
struct StateMachineParameters {
  // Touchdown link deflections: measured from the commanded virtual leg (hopping, Fig. 3.4)
  // or from the vertical (the high jump, Table 5.1).
  bool deflection_from_vertical = false;
  ThighShank touchdown_deflection_rad{0.26, 0.26};  // theta_defl
  double pre_touchdown_time_s = 0.080;              // T_pr_td
  ThighShank hold_time_s{0.060, 0.060};             // T_hd
  double thrust_time_s = 0.150;                     // T_thr
  double pre_liftoff_fraction = 0.85;               // p: THRUST ends below p x max deflection
  double pre_liftoff_angle_rad = 0.09;              // theta_pr_lo
  // PRE_LO sends the shank motors to factor x theta_pr_lo: 2 in Table 3.1, 1 in the text of
  // Sec. 3.2.1. Table 3.1's 2 leaves the knee 0.27 rad from the singularity, not 0.18.
  double pre_liftoff_shank_factor = 2.0;
  double pre_liftoff_time_s = 0.050;  // T_pr_lo
  // The thigh motor leaves THRUST for PRE_LO at the latest this long after the shank motor
  // (and after its own THRUST began), if its own p-trigger has not come first (not in the
  // thesis, whose p-triggers alone can leave the thigh thrusting until lift-off, the knee the
  // motors aim at past straight). The largest value, kPreLiftoffThighMaxLagRange_s.max,
  // leaves the p-triggers alone.
  double pre_liftoff_thigh_max_lag_s = kPreLiftoffThighMaxLagRange_s.max;
  // The thigh also leaves THRUST, if that comes before the lag, once the knee the motors aim
  // at (measured, link side) could no longer be back at straight this long after the shank
  // left THRUST (or after the thigh's own THRUST began, if later): a deep thrust leaves a wider
  // gap to close. The largest value, kPreLiftoffKneeStraightByRange_s.max, turns this off.
  double pre_liftoff_knee_straight_by_s = kPreLiftoffKneeStraightByRange_s.max;
  // The rate each motor is taken to close that gap at (link side), an assumption of the rule,
  // not a commanded rate: the motors slew at 13-14 rad/s when voltage-limited and take a few ms
  // to reach it (docs/CONTROL.md §4).
  double pre_liftoff_assumed_motor_rate_rad_s = 11.0;
  double pre_tof_time_s = 0.500;  // T_pr_tof (Table 3.2: 0.200; docs/CONTROL.md §4)
  // PRE_LO ends when every USEA deflection |theta_m / n_m - theta_link| is below this: the
  // potentiometers resolve 0.005 rad; the link settles on its motor within a few of those.
  double zero_usea_deflection_rad = 0.03;
  // The hop's velocity, lift-off to TOF: false, the displacement over the time (Sec. 3.1's
  // mean), whose resolution is one yaw count over the flight (about 0.9 cm/s); true, the
  // least-squares slope of every tick's position over time, the same mean for a flight at
  // constant horizontal velocity, with the count's quantisation averaged over the readings.
  bool hop_velocity_least_squares = false;
  VirtualLegHeuristic virtual_leg;
};

/// Limits checked every tick from the host's sensors; a fall ends the sequence.
struct HopSafetyParameters {
  // A torso below this is a fall; it must lie below the bottom of a hop's squat
  // (docs/CONTROL.md §4 gives the configured value's reason).
  double fall_torso_height_m = 0.20;
  // A joint this close to its limit (Table A.6) counts as joint-limit contact.
  double joint_limit_margin_rad = 0.01;
  // A joint this far beyond a Table A.6 limit, into its hard stop (K_c of Table A.7 then
  // pushes back with K_c x this), ends the sequence with the motors holding: contact is
  // reported, a blow this deep is not repeated (docs/CONTROL.md §5 gives the value's reason).
  double joint_limit_fault_rad = 0.20;
  // A hop (TOF to TOF) longer than this means the robot stopped hopping: a fault, motors
  // holding. A hop of the range takes 0.5-0.7 s.
  double max_hop_time_s = 2.0;
};

/// How far the fuzzy reference moves toward the desired profile per hop (Sec. 4.3). The
/// thesis prints 15 cm and 15 cm/s; Delta h_d's membership functions span +-2 cm, so the
/// height step is the 2 cm the rulebase covers (NOTES.md).
struct ReferenceParameters {
  double max_height_step_m = 0.02;
  double max_velocity_step_m_s = 0.15;
};

/// On-line adaptation (Eq. 3.7-3.8): the comm output of each active rule moves by
/// height_gain x certainty x e_h, the diff output by -velocity_gain x certainty x e_v (the
/// minus: Table 3.4's heuristic lowers theta_thr,diff for a velocity short of the desired).
struct AdaptationParameters {
  double height_gain_rad_m = 300.0;     // K1
  double velocity_gain_rad_m_s = 30.0;  // K2 (the sign is in the update, above)
  // true: both updates divided by the sum of the active rules' squared certainties, so the
  // output moves by K x e wherever the hop was (fuzzy::AdaptationGains); false: as printed.
  bool normalised = false;
  // The share of each update that moves every rule of the hop's v_o cells alike
  // (fuzzy::AdaptationGains); 0: Eq. 3.7-3.8 alone.
  double height_shared_fraction = 0;
  double velocity_shared_fraction = 0;
};

/// Training of one rule (Table 3.4).
struct TrainingParameters {
  double height_tolerance_m = 0.001;     // delta_h
  double velocity_tolerance_m_s = 0.01;  // delta_v
  double height_weight_rad_m = 30.0;     // w_h
  double velocity_weight_rad_m_s = 0.8;  // w_v
  int max_iterations = 400;              // a rule not trained by then is reported unconverged
  // false: Table 3.4's update, fixed weights w_h and w_v. true: Newton steps on how height
  // and velocity answer the two outputs, measured by finite differences (two extra test
  // hops) where a rule starts and again after a large step; the same tolerances decide
  // convergence.
  bool accelerated = false;
  double finite_difference_motor_rad = 1.0;  // the output step of the finite differences
  double max_step_motor_rad = 20.0;  // the largest change of an output in one accelerated step
  // true: after the training from static starts, every rule is trained again, seeded with its
  // first result, by test hops that start at the TOF ending one warm-up hop made with the
  // first rulebase's thrust for (h_o, v_o, 0, 0): the state a rule meets in hopping. The
  // targets are that TOF's height and velocity plus the rule's dh_d and dv_d.
  bool hopping_start_pass = true;
  int hopping_start_max_iterations = 400;  // test hops a rule may take in that pass
  // The seed of the first rule trained (2422): the thesis' simulation-trained result (Sec. 3.4).
  double first_rule_comm_motor_rad = 61.8;
  double first_rule_diff_motor_rad = 7.4;
};

struct HoppingParameters {
  StateMachineParameters state_machine;
  HopSafetyParameters safety;
  ReferenceParameters reference;
  AdaptationParameters adaptation;
  TrainingParameters training;
  // Membership function centres of h_o, v_o, dh_d, dv_d (Table 3.3), for training a rulebase
  // (a trained rulebase carries its own).
  std::array<std::vector<double>, 4> centres = {{{0.54, 0.58, 0.62},
                                                 {-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6},
                                                 {-0.02, 0.0, 0.02},
                                                 {-0.2, 0.0, 0.2}}};
};

/// Parses YAML text and applies overrides ("dotted.key=value"). Every problem is reported at
/// once (plant::ConfigError), each naming the key and its allowed range.
HoppingParameters ParseHoppingParameters(const std::string& yaml_text,
                                         const std::string& source_name,
                                         const std::vector<std::string>& overrides = {});
HoppingParameters LoadHoppingParameters(const std::filesystem::path& path,
                                        const std::vector<std::string>& overrides = {});

/// The shipped hopping configuration, relative to the configs directory.
inline constexpr char kHoppingConfigFile[] = "control/hopping.yaml";
/// Table 3.2's state machine as the thesis gives it (T_pr_tof aside) and the rulebase trained
/// for it: the shipped comparison for the default, whose state machine is tuned for range
/// (docs/CONTROL.md §4).
inline constexpr char kTable32HoppingConfigFile[] = "control/hopping-table-3-2.yaml";
inline constexpr char kTable32RulebaseFile[] = "rulebase/table-3-2.json";
std::filesystem::path DefaultHoppingConfigPath(const std::filesystem::path& config_dir_flag = {});

}  // namespace kurmet::control
