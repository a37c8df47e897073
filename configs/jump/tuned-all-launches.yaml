# Safe from every launch (drop, ground, hopping) on the nominal plant: the lowest primary
# TOF 0.796 m (drop), ground 0.799 m, hopping 0.818 m (docs/CONTROL.md §5). Made by
#   kurmetctl --local tune jump --launch drop,ground,hopping --params P --algorithm pso_gen \
#       --max-evals 2400 --workers 2 --seed 2
# from P, the drop-and-ground tuning of configs/jump/tuned-nominal.yaml (pso_gen, 6000, seed 2).
# Jump parameters tuned by a kurmet tuner job (pso_gen, 2400 evaluations, seed 2): primary TOF 0.796304 m, every constraint satisfied.
launch_height_m: 0.55000000000000004
all_jumps:
  pre_touchdown_time_s: 0.080000000000000002
  pre_liftoff_fraction: 0.84999999999999998
  pre_liftoff_angle_rad: 0.089999999999999997
  pre_tof_time_s: 0.5
  zero_usea_deflection_rad: 0.029999999999999999
crouch:
  touchdown_deflection_rad: {thigh: 0.41947441840987287, shank: 0.18989049148151504}
  hold_time_s: {thigh: 0.061309160319900205, shank: 0.19757501618902229}
  thrust_time_s: 0.22297953673825469
  pre_liftoff_time_s: 0.045890609628861816
  thrust_comm_motor_rad: 196.74908138225516
  thrust_diff_motor_rad: 12.440987504126932
primary:
  touchdown_deflection_rad: {thigh: 0.058183607059186015, shank: 0.48761594922257312}
  hold_time_s: {thigh: 0.11185940419237966, shank: 0.12338164777297037}
  thrust_time_s: 0.081230801781965262
  pre_liftoff_time_s: 0.10736357181210542
  thrust_comm_motor_rad: 162.56450064521579
  thrust_diff_motor_rad: 11.069651882195572
recovery:
  touchdown_deflection_rad: {thigh: 0.050078783241965311, shank: 0.069428331839721108}
  hold_time_s: {thigh: 0.14913404106434458, shank: 0.18695910913303943}
  thrust_time_s: 0.27180202423037714
  pre_liftoff_time_s: 0.056436216943337697
  thrust_comm_motor_rad: 72.152496091778332
  thrust_diff_motor_rad: 5.9795473965447563
