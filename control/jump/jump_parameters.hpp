// The high jump's parameters (Table 5.1, configs/jump/table-5-1.yaml): the primary jump that
// maximises the height and the recovery jump that dissipates its energy, each a set of the
// hopping state machine's values (deflection from the vertical, per-joint touchdown
// deflection and hold time, thrust and pre-liftoff times, and the thrust as Eq. 3.1-3.2's
// comm and diff), the TOF height the primary jump starts from, and the crouching jump that
// launches it from the ground (Sec. 5.3): the one format for jump parameters, for the tuner
// to write and `jump --params` to read.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/hopping_state_machine.hpp"

namespace kurmet::control {

/// One jump of the high jump: the values Table 5.1 changes from Table 3.2.
struct JumpPhaseParameters {
  ThighShank touchdown_deflection_rad;  // theta_defl, from the vertical
  ThighShank hold_time_s;               // T_hd
  double thrust_time_s = 0;             // T_thr
  double pre_liftoff_time_s = 0;        // T_pr_lo
  double thrust_comm_motor_rad = 0;     // theta_thr,comm
  double thrust_diff_motor_rad = 0;     // theta_thr,diff
};

/// The hopping state machine's values that Table 5.1 does not change, the same for every
/// jump: Table 3.2's, and the PRE_LO -> PRE_TOF threshold, kept with the jump rather than taken
/// from the hopping file, whose state machine is tuned for hopping
/// (configs/control/hopping.yaml).
struct AllJumpsParameters {
  double pre_touchdown_time_s = 0.080;     // T_pr_td
  double pre_liftoff_fraction = 0.85;      // p
  double pre_liftoff_angle_rad = 0.09;     // theta_pr_lo
  double pre_tof_time_s = 0.5;             // T_pr_tof
  double zero_usea_deflection_rad = 0.03;  // every USEA below this after lift-off: PRE_TOF
};

struct JumpParameters {
  double launch_height_m = 0.55;  // h_o of the primary jump (Table 5.1), v_o = 0
  AllJumpsParameters all_jumps;
  // The ground launch's crouching jump (Sec. 5.3; not in Table 5.1): from standing in its
  // touchdown pose, one hop to about the launch height.
  JumpPhaseParameters crouch;
  JumpPhaseParameters primary;
  JumpPhaseParameters recovery;
};

/// The hopping state machine's values with a jump's in place: deflection from the vertical,
/// the phase's deflections and times, the values shared by all jumps, hopping's rule for a
/// deep thrust off; everything else (the shank factor, the thigh's lag, the virtual leg) as in
/// hopping.
StateMachineParameters JumpStateMachine(const StateMachineParameters& hopping,
                                        const AllJumpsParameters& all_jumps,
                                        const JumpPhaseParameters& phase);

/// The thigh and shank thrusts of a phase (Eq. 3.1-3.2).
HopThrust JumpThrust(const JumpPhaseParameters& phase);

/// Throws plant::ConfigError listing every problem, each naming the key and its allowed
/// range or what it expects (source_name prefixes them).
JumpParameters ParseJumpParameters(const std::string& yaml_text, const std::string& source_name);
JumpParameters LoadJumpParameters(const std::filesystem::path& path);

/// The parameters as a YAML document in the format ParseJumpParameters reads (every value
/// written exactly: it parses back to the same numbers); header: comment lines put first.
std::string JumpParametersToYaml(const JumpParameters& parameters, const std::string& header = {});

/// configs/jump/table-5-1.yaml in the configs directory.
std::filesystem::path DefaultJumpParametersPath(const std::filesystem::path& config_dir_flag = {});

}  // namespace kurmet::control
