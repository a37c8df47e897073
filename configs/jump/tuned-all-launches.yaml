# Safe from every launch (drop, ground, hopping) on the nominal plant: the lowest primary
# TOF 0.784 m (ground), drop 0.802 m, hopping 0.800 m (docs/CONTROL.md §5). Made by
#   kurmetctl --local tune jump --launch drop,ground,hopping --params P --algorithm pso_gen \
#       --max-evals 2400 --workers 2 --seed 2
# from P, the drop-and-ground tuning of configs/jump/tuned-nominal.yaml (pso_gen, 6000, seed 2).
# Jump parameters tuned by a kurmet tuner job (pso_gen, 2400 evaluations, seed 2): primary TOF 0.784143 m, every constraint satisfied.
launch_height_m: 0.55000000000000004
all_jumps:                              # what Table 5.1 leaves as Table 3.2's (T_pr_tof: 0.5 s, docs/CONTROL.md §4)
  pre_touchdown_time_s: 0.080           # Table 3.2 T_pr_td
  pre_liftoff_fraction: 0.85            # Table 3.2 p
  pre_liftoff_angle_rad: 0.09           # Table 3.2 theta_pr_lo
  pre_tof_time_s: 0.500                 # the choice of docs/CONTROL.md §4 (Table 3.2: 0.200)
  zero_usea_deflection_rad: 0.03        # choice: PRE_LO -> PRE_TOF threshold (Table 3.2's machine's)
crouch:
  touchdown_deflection_rad: {thigh: 0.27870882507626876, shank: 0.29738102007666972}
  hold_time_s: {thigh: 0.16982480131011485, shank: 0.19970145439926348}
  thrust_time_s: 0.19506203627981086
  pre_liftoff_time_s: 0.0329536065332642
  thrust_comm_motor_rad: 92.546837726174786
  thrust_diff_motor_rad: 25.258678994594483
primary:
  touchdown_deflection_rad: {thigh: 0.13359864328612009, shank: 0.42725376446877145}
  hold_time_s: {thigh: 0.11532641732581239, shank: 0.14524540280624285}
  thrust_time_s: 0.071248268281377258
  pre_liftoff_time_s: 0.074693860838923126
  thrust_comm_motor_rad: 154.23105286470064
  thrust_diff_motor_rad: -11.913823674107858
recovery:
  touchdown_deflection_rad: {thigh: 0.050000000000000003, shank: 0.10085646771415108}
  hold_time_s: {thigh: 0.083532310418754571, shank: 0.18334856115240478}
  thrust_time_s: 0.26311485494726011
  pre_liftoff_time_s: 0.058284954297371482
  thrust_comm_motor_rad: 86.957944693370294
  thrust_diff_motor_rad: 4.6022423681539344
