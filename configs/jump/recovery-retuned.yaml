# Table 5.1 with the recovery jump retuned for the nominal simulated plant (docs/CONTROL.md
# §5): Table 5.1's recovery leaves this plant's next TOF at 0.69 m, above the hopping range
# (0.54-0.62 m), with the knee in its stop; these values land it at 0.61 m with both joints
# clear of their limits. The crouch and the primary jump are table-5-1.yaml's. Run it with
# `kurmetctl jump --primary --recovery --params configs/jump/recovery-retuned.yaml`.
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
  touchdown_deflection_rad: {thigh: 0.15, shank: 0.15}  # Table 5.1: 0.25, 0.25
  hold_time_s: {thigh: 0.0, shank: 0.0}
  thrust_time_s: 0.040                  # Table 5.1: 0.080
  pre_liftoff_time_s: 0.070
  thrust_comm_motor_rad: 50.0           # Table 5.1: 68
  thrust_diff_motor_rad: 10.0
