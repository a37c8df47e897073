# Fuzzy-controlled hopping (thesis Chapter 3): the hopping state machine of Tables 3.1-3.2,
# the safety limits, the fuzzy reference's rate limit, on-line adaptation and training.
# Choice: in the shipped file seven of the state machine's eight values of Table 3.2 (marked
# "tuned") are a tuner job's for the widest stable range (kurmetctl tune hop --for range:
# pso_gen, 480 evaluations, seed 1, rounded to 3 digits; docs/CONTROL.md §4); T_pr_tof is
# chosen by hand. The shipped rulebase/nominal.json is trained for this file;
# control/hopping-table-3-2.yaml has Table 3.2's values.
# Every key is required; kurmet names a missing, unknown or out-of-range key with its range.
# Choices the thesis left open are marked "choice" and explained in docs/CONTROL.md.
state_machine:
  deflection_from_vertical: false       # Sec. 3.2.1: deflection from the virtual leg (Fig. 3.4)
  touchdown_deflection_rad:             # tuned; Table 3.2 theta_defl 0.26
    thigh: 0.267
    shank: 0.267
  pre_touchdown_time_s: 0.118           # tuned; Table 3.2 T_pr_td 0.080
  hold_time_s:                          # tuned; Table 3.2 T_hd 0.060
    thigh: 0.014
    shank: 0.014
  thrust_time_s: 0.100                  # tuned; Table 3.2 T_thr 0.150
  pre_liftoff_fraction: 0.716           # tuned; Table 3.2 p = 85 %
  pre_liftoff_angle_rad: 0.182          # tuned; Table 3.2 theta_pr_lo 0.09
  pre_liftoff_shank_factor: 2.0         # choice: Table 3.1's 2 theta_pr_lo (the text says 1)
  pre_liftoff_time_s: 0.030             # tuned; Table 3.2 T_pr_lo 0.050
  pre_liftoff_thigh_max_lag_s: 0.020    # choice: the thigh leaves THRUST at most this after the shank (docs/CONTROL.md §4)
  pre_liftoff_knee_straight_by_s: 0.045    # choice: the thigh leaves sooner when the knee the motors aim at could not be straight by this after the shank left (docs/CONTROL.md §4)
  pre_liftoff_assumed_motor_rate_rad_s: 11.0 # choice: link side, the rate each motor is assumed to close the knee gap at (docs/CONTROL.md §4)
  pre_tof_time_s: 0.400                 # choice, not the tuner's 0.105 (docs/CONTROL.md §4); Table 3.2 0.200
  zero_usea_deflection_rad: 0.045       # choice: PRE_LO -> PRE_TOF threshold (docs/CONTROL.md §4)
  hop_velocity_least_squares: true      # choice: the least-squares slope of the flight, not Sec. 3.1's endpoints (docs/CONTROL.md §4)
  virtual_leg:                          # Table 3.2 theta_vl, read as in docs/CONTROL.md
    angle_scale_rad: 0.12
    velocity_scale_m_s: 0.8
    height_ref_m: 0.58
    height_scale_m: 0.6                 # choice, not the reading's 0.08, with which the fast hops at 0.62 m alternate (docs/CONTROL.md §4)
    max_angle_rad: 0.3                  # choice: clamp
safety:
  fall_torso_height_m: 0.20             # choice: a torso below this is a fall
  joint_limit_margin_rad: 0.01          # choice: this close to a Table A.6 limit is contact
  joint_limit_fault_rad: 0.20           # choice: this far into a hard stop ends the sequence
  max_hop_time_s: 2.0                   # choice: a longer hop (TOF to TOF) is a fault
reference:                              # Sec. 4.3 rate limit of the fuzzy reference, per hop
  max_height_step_m: 0.02               # choice: the thesis' "15 cm" is beyond dh_d's +-2 cm
  max_velocity_step_m_s: 0.15           # Sec. 4.3
adaptation:                             # Eq. 3.7-3.8
  height_gain_rad_m: 60.0               # choice: K1 (docs/CONTROL.md §4; Table 3.2's machine: 300)
  velocity_gain_rad_m_s: 15.0           # choice: K2 (docs/CONTROL.md §4; Table 3.2's machine: 30)
  normalised: true                      # choice: the output moves by K x e wherever the hop was (docs/CONTROL.md §4)
  height_shared_fraction: 0.85          # choice: the share of each comm update that moves every rule of the hop's v_o cells (docs/CONTROL.md §4)
  velocity_shared_fraction: 0.5         # choice: the same for the diff update
training:                               # Table 3.4
  height_tolerance_m: 0.001             # delta_h
  velocity_tolerance_m_s: 0.01          # delta_v
  height_weight_rad_m: 30.0             # w_h
  velocity_weight_rad_m_s: 0.8          # w_v
  max_iterations: 400                   # choice
  accelerated: false                    # choice: Table 3.4 (true: Newton steps on finite differences)
  hopping_start_pass: true              # choice: a second pass from the TOF after a warm-up hop
  hopping_start_max_iterations: 400     # choice: test hops a rule may take in that pass
  finite_difference_motor_rad: 8.0      # choice: output step of the finite differences
  max_step_motor_rad: 20.0              # choice: largest change of an output per accelerated step
  first_rule_comm_motor_rad: 61.8       # Sec. 3.4, the seed of rule 2422
  first_rule_diff_motor_rad: 7.4
fuzzy:
  centres:                              # Table 3.3
    h_o: [0.54, 0.58, 0.62]
    v_o: [-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6]
    dh_d: [-0.02, 0.0, 0.02]
    dv_d: [-0.2, 0.0, 0.2]
