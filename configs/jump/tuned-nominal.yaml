# The high jump tuned for the nominal simulated plant (docs/CONTROL.md §5): the primary and
# recovery values of Table 5.1 searched by `kurmetctl tune jump` for the highest primary
# jump whose both jumps keep every joint inside its limits, the shank safe at lift-off, no
# amplifier folded back and the TOF after the recovery in the hopping range (0.54-0.62 m),
# from the drop launch. Made by
#   kurmetctl --local tune jump --params configs/jump/table-5-1.yaml --algorithm pso_gen \
#       --max-evals 2400 --workers 2 --seed 1
# The crouch and the launch height are table-5-1.yaml's.
# Jump parameters tuned by a kurmet tuner job (pso_gen, 2400 evaluations, seed 1): primary TOF 0.832728 m, every constraint satisfied.
launch_height_m: 0.55000000000000004
all_jumps:
  pre_touchdown_time_s: 0.080000000000000002
  pre_liftoff_fraction: 0.84999999999999998
  pre_liftoff_angle_rad: 0.089999999999999997
  pre_tof_time_s: 0.5
  zero_usea_deflection_rad: 0.029999999999999999
crouch:
  touchdown_deflection_rad: {thigh: 0.34999999999999998, shank: 0.40000000000000002}
  hold_time_s: {thigh: 0.059999999999999998, shank: 0.059999999999999998}
  thrust_time_s: 0.14999999999999999
  pre_liftoff_time_s: 0.070000000000000007
  thrust_comm_motor_rad: 76
  thrust_diff_motor_rad: 7
primary:
  touchdown_deflection_rad: {thigh: 0.081866820350352323, shank: 0.46472451770279188}
  hold_time_s: {thigh: 0.15453701447545726, shank: 0.13712738772495187}
  thrust_time_s: 0.2490860335953777
  pre_liftoff_time_s: 0.051399581017434123
  thrust_comm_motor_rad: 198.06072273041164
  thrust_diff_motor_rad: -30
recovery:
  touchdown_deflection_rad: {thigh: 0.075663744742904174, shank: 0.058360048434906407}
  hold_time_s: {thigh: 0.0010982490321985604, shank: 0.19944502964877717}
  thrust_time_s: 0.22690331630842067
  pre_liftoff_time_s: 0.070650591419620282
  thrust_comm_motor_rad: 2.8894177080718335
  thrust_diff_motor_rad: 17.778241922981142
