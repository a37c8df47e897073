# Table 5.1: the high jump state machine, the hopping state machine of configs/control/
# hopping.yaml run with these values (link deflections from the vertical, NOTES.md). Every
# other value (T_pr_td, p, theta_pr_lo, T_pr_tof, the safety limits) is hopping's.
launch_height_m: 0.55                   # h_o of the primary jump, v_o = 0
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
