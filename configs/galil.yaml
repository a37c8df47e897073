# The Galil DMC-4040 link (galil/galil_config.hpp): where the controller is, how KURMET is
# wired to it and the servo settings sent at connect. Protocol facts are from
# shared/research/galil.md (section numbers below); keys marked "choice" are ours.
# Every key is required; unknown keys are errors. Override any key with
#   --galil-set dotted.key=value   (e.g. --galil-set connection.host=192.168.1.40)

connection:
  host: 127.0.0.1                       # choice: the emulator on this machine; a galil:// URL names the robot's
  tcp_port: 23                          # §1.1: the command channel
  udp_port: 60007                       # §1.1: data records (DR), gclib's port

motors:                                 # plant::MotorCommand's motors, motor side
  encoder_counts_per_rev: 2000.0        # as configs/plant/kurmet.yaml sensors (500-line quadrature)
  axis:                                 # choice: the axis (A-D) driving each motor
    right_thigh: A
    right_shank: B
    left_thigh: C
    left_shank: D

auxiliary_encoders:                     # the TD inputs of the axes (§3.2 aux position)
  boom_yaw:                             # theta_B1
    axis: A                             # choice
    counts_per_rev: 10000.0             # as the plant's boom encoders (2500-line quadrature)
    zero_rad: 0.0                       # the angle at count 0
  boom_pitch:                           # theta_B2
    axis: B                             # choice
    counts_per_rev: 10000.0
    zero_rad: 1.5707963267948966        # choice: counts zeroed with the boom level (pi/2, App. C)
  torso:                                # theta_torso
    axis: C                             # choice
    counts_per_rev: 10000.0             # as the plant's torso encoder
    zero_rad: 0.0

potentiometers:                         # @AN[1-4], the axis blocks' analog fields at AQ 2 (±10 V)
  right_hip:
    analog_input: 1                     # choice
    v_per_rad: 1.0                      # as the plant's sensors.potentiometer_v_per_rad
    offset_v: 0.0                       # volts at 0 rad, as sensors.potentiometer_offset_v
  right_knee:
    analog_input: 2
    v_per_rad: 1.0
    offset_v: 0.0
  left_hip:
    analog_input: 3
    v_per_rad: 1.0
    offset_v: 0.0
  left_knee:
    analog_input: 4
    v_per_rad: 1.0
    offset_v: 0.0

foot_switches:                          # @IN[1-8], record byte 6 (§3.1)
  right:
    digital_input: 1                    # choice
    active_high: true                   # contact when the input reads 1 (polarity UNVERIFIED, §7)
  left:
    digital_input: 2
    active_high: true

# Sent to the four motor axes at connect, in the controller's units (§2.3), with OE 1 and
# AQ n,2 for the potentiometers' inputs (galil/link_mapping.hpp). KP and KD are the
# plant's position loop (configs/plant/kurmet.yaml position_loop: 12 A/rad, 0.08 A s/rad)
# at the sample below, for an amplifier gain of 2 A/V (AZBDC20A8: ±20 A for ±10 V; choice,
# not measured): KP = 12 A/rad * (2 pi / 2000 rad/count) / (2 A/V) / (9.998/32767 V) and
# KD = KP's term for 0.08 A s/rad over one sample's error difference (both recomputed from
# the plant's file in tests/galil/link_mapping_test.cpp).
servo:
  kp: 61.75                             # 0-1023.875, step 1/8
  kd: 843.5                             # 0-4095.875, step 1/8
  ki: 0.0                               # no integral term, as the plant's loop
  torque_limit_v: 6.0                   # TL, continuous (0-9.998): 12 A at 2 A/V, the amplifier's
                                        # continuous current (kurmet.yaml amplifier)
  peak_torque_limit_v: 9.99             # TK, peak (0-9.99, 0 = none): 19.98 A at 2 A/V, TK's most,
                                        # just under the amplifier's 20 A peak
  error_limit_counts: 16384             # ER: the controller's default, 8 motor revolutions; the
                                        # motor is turned off beyond it (OE 1, sent with it)
  sample_time_tm: 500                   # TM: a 488.28 µs sample (TM / 1024 ms, §2.3)

contour:
  dt: 1                                 # segments of 2^1 samples = 976.5625 µs at TM 500 (§2.5)

link:                                   # the host side (galil/galil_link.hpp); all choices
  buffered_segments: 3                  # contour segments kept queued: the host's slack for a late
                                        # tick, and the setpoints' latency in ticks (2.9 ms)
  watchdog_samples: 8                   # kwdog: samples the queue may run empty while streaming
                                        # before the controller's watchdog turns the motors off:
                                        # 3 x 2 + 8 samples = 6.8 ms after the host's last
                                        # segment, within the 10 ms safety bound
  connect_timeout_s: 2.0                # TCP connect
  setup_timeout_s: 1.0                  # each reply at connect and while preparing
  loop_timeout_s: 0.02                  # each reply and data record in the control loop: beyond,
                                        # the link is lost (20 ticks; EPICS: 3 missed records)
  prepare_motor_speed_rad_s: 2.0        # motor side: how fast the legs are servoed to the start
                                        # pose while the torso is held
  joint_limit_margin_rad: 0.1           # the interlock: a potentiometer reading this far beyond its
                                        # joint's hard stops (Table A.6) stops the run; a hop
                                        # presses the stops by millimetres
  motor_overspeed_factor: 1.2           # the interlock: a motor faster than this times its no-load
                                        # speed (48 V / k_b = 1739 rad/s) stops the run; the
                                        # springs drive the motors to 1.03 times it in the
                                        # shipped machine's thrusts (Table 4.3, simulated)
