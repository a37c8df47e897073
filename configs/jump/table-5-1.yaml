# Table 5.1: the high jump state machine, the hopping state machine of configs/control/
# hopping.yaml run with these values (link deflections from the vertical, NOTES.md) and
# with all_jumps' T_pr_td, p, theta_pr_lo and T_pr_tof, Table 3.2's, and its PRE_TOF
# threshold, Table 3.2's machine's (the shipped hopping machine is tuned for hopping). Every
# other value (the safety limits, the virtual leg) is hopping's.
launch_height_m: 0.55                   # h_o of the primary jump, v_o = 0
all_jumps:                              # what Table 5.1 leaves as Table 3.2's (T_pr_tof: 0.5 s, docs/CONTROL.md §4)
  pre_touchdown_time_s: 0.080           # Table 3.2 T_pr_td
  pre_liftoff_fraction: 0.85            # Table 3.2 p
  pre_liftoff_angle_rad: 0.09           # Table 3.2 theta_pr_lo
  pre_tof_time_s: 0.500                 # the choice of docs/CONTROL.md §4 (Table 3.2: 0.200)
  zero_usea_deflection_rad: 0.03        # choice: PRE_LO -> PRE_TOF threshold (Table 3.2's machine's)
crouch:                                 # the ground launch (Sec. 5.3; kurmet's, not Table 5.1)
  touchdown_deflection_rad: {thigh: 0.35, shank: 0.40}  # the standing pose
  hold_time_s: {thigh: 0.060, shank: 0.060}
  thrust_time_s: 0.150
  pre_liftoff_time_s: 0.070
  thrust_comm_motor_rad: 76.0
  thrust_diff_motor_rad: 7.0
primary:                                # maximises the jump height
  touchdown_deflection_rad: {thigh: 0.35, shank: 0.40}
  hold_time_s: {thigh: 0.085, shank: 0.105}
  thrust_time_s: 0.145
  pre_liftoff_time_s: 0.070             # the 70 ms anti-thrust (Sec. 5.2)
  thrust_comm_motor_rad: 145.0
  thrust_diff_motor_rad: 5.0
recovery:                               # dissipates the primary jump's energy
  touchdown_deflection_rad: {thigh: 0.25, shank: 0.25}
  hold_time_s: {thigh: 0.0, shank: 0.0}
  thrust_time_s: 0.080
  pre_liftoff_time_s: 0.070
  thrust_comm_motor_rad: 68.0
  thrust_diff_motor_rad: 10.0
