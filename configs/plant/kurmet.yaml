# KURMET plant parameters (SI units; the unit is in every key).
# Source: the thesis (shared/spec/kurmet-thesis.txt) with the corrections of shared/spec/NOTES.md.
# Keys marked "choice" are not given by the thesis; docs/ARCHITECTURE.md explains each value.
# Every key is required; unknown keys are errors. Override any key with
#   --plant-set dotted.key=value   (e.g. --plant-set ground.kinetic_friction=0.2)

gravity_m_s2: 9.81                      # standard gravity

boom:
  pivot_height_m: 0.5                   # Table 2.1 Boom1 d; Sec. 2.2.1 anchor 0.5 m above ground
  pivot_to_torso_frame_m: 2.08          # Table 2.1 Torso d (NOTES.md: L = 2.08 m, not 0.28 m)
  boom2:                                # Boom2 link (Boom1 is massless, NOTES.md)
    mass_kg: 2.70                       # Table A.1
    com_m: [0.0, -1.0, 0.0]             # Table A.2, Boom2 D-H frame
    inertia_kg_m2:                      # Table A.3, about the Boom2 frame origin (pitch axis)
      xx: 3.60
      yy: 4.10e-3
      zz: 3.60
      xy: 0.0
      xz: 0.0
      yz: 0.0
  yaw_damping_nm_s_rad: 0.0             # choice: boom bearing friction is not in the thesis
  pitch_damping_nm_s_rad: 0.0           # choice: idem

torso:
  mass_kg: 12.1                         # Table A.1
  com_m: [0.138, 0.0008, 0.0849]        # Table A.2, Torso D-H frame
  inertia_kg_m2:                        # Table A.3, about the Torso frame origin
    xx: 0.218
    yy: 0.470
    zz: 0.334
    xy: 1.76e-3
    xz: 0.159
    yz: 4.82e-3
  width_m: 0.18                         # Sec. 2.2.1 leg separation; App. C "l"
  locked_pitch_rad: 0.0                 # Sec. 2.2.1: pinned upright (theta_torso = 0)

legs:
  zscrew_offset_m: 0.09                 # Table 2.1 ZScrew d (torso centre, 2.17 m from the pivot)
  hip_offset_m: 0.09                    # Table 2.1: right thigh d = -0.09, left thigh d = +0.09
  thigh_length_m: 0.25                  # Sec. 2.2.1 (Table 2.1 prints the shank offset as d)
  thigh_mass_kg: 0.81                   # Table A.1
  right_thigh_com_m: [0.0784, -0.0001, -0.0037]   # Table A.2
  left_thigh_com_m: [0.0784, -0.0001, 0.0015]     # Table A.2
  thigh_inertia_kg_m2:                  # Table A.3 (xz: -2.10e-4, NOTES.md typo fix)
    xx: 3.90e-4
    yy: 1.27e-2
    zz: 1.27e-2
    xy: -1.60e-5
    xz: -2.10e-4
    yz: 0.0
  shank_length_m: 0.25                  # Sec. 2.2.1
  shank:
    mass_kg: 0.63                       # Table A.1
    com_m: [0.0964, -0.0003, -0.0002]   # Table A.2
    inertia_kg_m2:                      # Table A.3
      xx: 2.38e-4
      yy: 1.16e-2
      zz: 1.16e-2
      xy: -2.0e-6
      xz: -1.00e-6
      yz: 0.0

joint_limits:
  hip_min_rad: -1.232                   # Table A.6
  hip_max_rad: 1.232                    # Table A.6
  knee_min_rad: 0.0                     # Table A.6: the knee singularity stop
  knee_max_rad: 2.175                   # Table A.6
  stiffness_nm_rad: 1000.0              # choice: stiff one-sided stop
  damping_nm_s_rad2: 50.0               # choice: Hunt-Crossley damping, times the penetration

usea:
  spring_stiffness_nm_rad: 30.0         # K_s, Table A.7 (validated in Sec. 2.5.1)
  pretension_torque_nm: 2.0             # tau_p, Table A.7
  hardstop_stiffness_nm_rad: 300.0      # K_c, Table A.7
  hardstop_damping_nm_s_rad2: 60.0      # lambda_c, Table A.7

motor:                                  # Maxon Powermax EC-30, Table A.4
  torque_constant_nm_a: 0.0276          # k_tau_m
  back_emf_constant_v_s_rad: 0.0276     # k_b
  winding_resistance_ohm: 0.386         # R
  inertia_kg_m2: 4.73e-6                # J_m, rotor + gearbox, motor side
  damping_nm_s_rad: 3.5e-6              # B_m (Eq. A.2)
  coulomb_friction_nm: 0.0              # choice: the no-load current's Coulomb part would be
                                        #   0.0056 (docs/ARCHITECTURE.md); 0 as in Eq. 2.13
  coulomb_friction_band_rad_s: 1.0      # choice: smoothing of the friction's sign

gearbox:
  ratio: 126.0                          # n_m, Table A.5
  forward_efficiency: 0.72              # eta_f, Table A.5
  backward_efficiency: 0.55             # eta_b, Table A.5 / Sec. 2.5.1
  efficiency_band_motor_rad_s: 1.0      # choice: tanh smoothing of Eq. 2.21 (NOTES.md)

amplifier:                              # AMC AZBDC20A8, Table A.8 / Sec. 2.2.2
  peak_current_a: 20.0
  continuous_current_a: 12.0
  peak_duration_s: 2.0

supply:                                 # TDK-Lambda SWS600L-48 units, Table A.9
  voltage_v: 48.0                       # V_max, the output voltage
  unit_peak_current_a: 13.0             # peak output current of one unit
  unit_peak_power_w: 624.0              # peak output power of one unit
  units_per_leg: 3                      # six units in two arrays of three, one array per leg

position_loop:                          # the Galil's motor position loop (App. B)
  servo_period_s: 0.001                 # App. B: encoder sampled at 10^3 Hz
  proportional_gain_a_rad: 12.0         # choice: ~40 Hz closed loop on J_m (docs/ARCHITECTURE.md)
  derivative_gain_a_s_rad: 0.08         # choice: damping ratio ~0.9

ground:                                 # Table A.10, per contact point
  normal_stiffness_n_m: 17500.0
  tangential_stiffness_n_m: 17500.0
  normal_damping_n_s_m: 250.0
  tangential_damping_n_s_m: 250.0
  static_friction: 0.4
  kinetic_friction: 0.3

foot:
  radius_m: 0.028                       # choice: not in the thesis (NOTES.md); DynaMechs model
  contact_points: 11                    # Sec. 2.3.4: points spread on the foot arc
  arc_half_angle_rad: 1.5707963267948966  # the whole hemisphere, +-90 deg about the shank axis

sensors:
  motor_encoder_counts_per_rev: 2000.0  # choice: 500-line quadrature encoder on the motor
  boom_encoder_counts_per_rev: 10000.0  # choice: 2500-line quadrature shaft encoders
  torso_encoder_counts_per_rev: 10000.0 # choice
  potentiometer_v_per_rad: 1.0          # choice: hip / knee potentiometer gain
  potentiometer_offset_v: 0.0           # choice: output at 0 rad
  adc_bits: 12                          # Sec. 2.2.2: 12-bit ADC on the Galil analog inputs
  adc_min_v: -10.0                      # Galil DMC-4040 analog input range
  adc_max_v: 10.0
  contact_switch_threshold_n: 5.0       # choice: foot switch closes above this normal force

integration:
  control_period_s: 0.001               # Sec. 2.2.2: host setpoints every 1 ms
