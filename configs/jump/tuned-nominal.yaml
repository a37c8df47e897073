# The high jump tuned for the nominal simulated plant (docs/CONTROL.md §5): the primary and
# recovery values of Table 5.1 searched by `kurmetctl tune jump` for the highest primary
# jump whose both jumps keep every joint inside its limits, the shank safe at lift-off, no
# amplifier folded back and the TOF after the recovery in the hopping range (0.54-0.62 m).
# Made in three runs, each from the last one's file: --algorithm isres --max-evals 3000
# --seed 1 from configs/jump/table-5-1.yaml, then the default cobyla with --max-evals 600
# twice. The crouch and the launch height are table-5-1.yaml's.
launch_height_m: 0.55000000000000004
all_jumps:                              # what Table 5.1 leaves as Table 3.2's (T_pr_tof: 0.5 s, docs/CONTROL.md §4)
  pre_touchdown_time_s: 0.080           # Table 3.2 T_pr_td
  pre_liftoff_fraction: 0.85            # Table 3.2 p
  pre_liftoff_angle_rad: 0.09           # Table 3.2 theta_pr_lo
  pre_tof_time_s: 0.500                 # the choice of docs/CONTROL.md §4 (Table 3.2: 0.200)
  zero_usea_deflection_rad: 0.03        # choice: PRE_LO -> PRE_TOF threshold (Table 3.2's machine's)
crouch:
  touchdown_deflection_rad: {thigh: 0.34999999999999998, shank: 0.40000000000000002}
  hold_time_s: {thigh: 0.059999999999999998, shank: 0.059999999999999998}
  thrust_time_s: 0.14999999999999999
  pre_liftoff_time_s: 0.070000000000000007
  thrust_comm_motor_rad: 76
  thrust_diff_motor_rad: 7
primary:
  touchdown_deflection_rad: {thigh: 0.19704784461152322, shank: 0.30678700170704326}
  hold_time_s: {thigh: 0.16018762860284136, shank: 0.17292487504090387}
  thrust_time_s: 0.26643304954852137
  pre_liftoff_time_s: 0.078681592915892024
  thrust_comm_motor_rad: 200
  thrust_diff_motor_rad: 18.813901090958964
recovery:
  touchdown_deflection_rad: {thigh: 0.050000000000000003, shank: 0.050000000000000003}
  hold_time_s: {thigh: 0.031511992034811205, shank: 0.12814789960452863}
  thrust_time_s: 0.28880824462895344
  pre_liftoff_time_s: 0.085081183290251799
  thrust_comm_motor_rad: 64.206597646641953
  thrust_diff_motor_rad: 7.3792902806457725
