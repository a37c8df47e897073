// The Galil link's configuration (configs/galil.yaml): where the controller is, how the
// robot is wired to it (which axis drives which motor, which auxiliary encoder, analog and
// digital input reads which sensor, with their scales) and the servo settings sent at
// connect. Loaded like the plant's: every problem at once in one plant::ConfigError, each
// naming the key and its allowed range.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "galil/data_record.hpp"
#include "galil/result.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::galil {

/// The motors' names in plant::MotorCommand's order, as the configuration's keys
/// (motors.axis.<name>) and the link's messages name them.
inline constexpr std::array<const char*, plant::kNumMotors> kMotorNames = {
    "right_thigh", "right_shank", "left_thigh", "left_shank"};

/// An auxiliary encoder (the TD input of an axis) and its angle: counts * 2 pi /
/// counts_per_rev + zero_rad.
struct AuxEncoderConfig {
  int axis = 0;  // 0 = A ... 3 = D
  double counts_per_rev = 0;
  double zero_rad = 0;  // the angle at count 0
};

/// A joint potentiometer on an analog input (@AN[n], the analog field of axis n's block, at
/// AQ 2, ±10 V, which the link sets at connect): joint angle = (volts - offset_v) / v_per_rad.
struct PotentiometerConfig {
  int analog_input = 0;  // 1-4
  double v_per_rad = 0;
  double offset_v = 0;  // volts at 0 rad
};

/// A foot switch on a digital input (@IN[n]).
struct FootSwitchConfig {
  int digital_input = 0;    // 1-8
  bool active_high = true;  // the foot is in contact when the input reads 1 (else when 0)
};

/// The servo settings sent to every motor axis at connect, in the controller's units.
struct ServoConfig {
  double kp = 0;                   // KP, proportional gain
  double kd = 0;                   // KD, derivative gain
  double ki = 0;                   // KI, integrator gain
  double torque_limit_v = 0;       // TL, continuous torque limit
  double peak_torque_limit_v = 0;  // TK, peak torque limit (0: none, TL limits alone)
  /// ER: the position error beyond which the controller turns the axis' motor off, as OE 1
  /// has it (galil.md §2.3: ER alone does not); the link sends OE 1 with ER.
  int error_limit_counts = 0;
};

/// The host side of the link (galil/galil_link.hpp): choices, not the controller's settings.
struct LinkSettings {
  /// Contour segments kept queued ahead of the one executing: the host's slack for a late
  /// tick, and the setpoints' latency in ticks.
  int buffered_segments = 0;
  /// Samples the buffer may be empty while streaming before the watchdog turns the motors
  /// off (kwdog): with 3 segments queued, the motors stop at most 3 x 2 + 8 samples (6.8 ms
  /// at TM 500) after the host's last segment, within issue 12's 10 ms.
  int watchdog_samples = 0;
  double connect_timeout_s = 0;  // TCP connect
  double setup_timeout_s = 0;    // each reply at connect and in Prepare
  /// Each reply in the control loop, and the longest wait for a data record: beyond either
  /// the link is lost (galil.md §1.7: EPICS declares a link dead after 3 missed records;
  /// 20 ms is 20 ticks).
  double loop_timeout_s = 0;
  /// The fastest the legs are servoed from where they are to the start pose in Prepare,
  /// motor side (the simulated robot starts in the pose; the real legs must be moved there).
  double prepare_motor_speed_rad_s = 0;
  /// How far beyond its hard stops a potentiometer may read before the interlock stops the
  /// run (galil/link_interlocks.hpp).
  double joint_limit_margin_rad = 0;
  /// How many times its no-load speed (supply volts / k_b) a motor may turn before the
  /// interlock stops the run: the springs drive a motor past its no-load speed in a thrust.
  double motor_overspeed_factor = 0;
};

struct GalilConfig {
  std::string host;  // host name or IP address of the controller
  int tcp_port = 0;  // command channel
  int udp_port = 0;  // data records (DR)
  /// The axis (0 = A ... 3 = D) of each motor, in plant::MotorCommand's order (right thigh,
  /// right shank, left thigh, left shank).
  std::array<int, plant::kNumMotors> motor_axis{};
  double motor_counts_per_rev = 0;  // the motor encoders (count 0 = motor angle 0)
  AuxEncoderConfig boom_yaw;
  AuxEncoderConfig boom_pitch;  // theta_B2: pi/2 when the boom is level
  AuxEncoderConfig torso;
  /// Right hip, right knee, left hip, left knee (plant::SensorReadings' order).
  std::array<PotentiometerConfig, 4> potentiometers;
  std::array<FootSwitchConfig, 2> foot_switches;  // right, left
  ServoConfig servo;
  /// TM: the servo sample in the controller's units; the real sample is TM / 1024 ms
  /// (galil.md §2.3: TM 1000 is 976.5625 µs).
  double sample_time_tm = 0;
  /// DT: each contour segment lasts 2^contour_dt samples.
  int contour_dt = 0;
  LinkSettings link;
};

/// The servo sample in seconds: TM / 1024 ms.
double SampleTimeSeconds(const GalilConfig& config);
/// One contour segment in seconds: 2^DT samples.
double ContourSegmentSeconds(const GalilConfig& config);

/// 'A' + axis.
char AxisLetter(int axis);

/// Parses YAML text (source_name prefixes every message), applies overrides of the form
/// "dotted.key=value" (value in YAML syntax, as --plant-set's) and validates it: unknown,
/// missing, mistyped and out-of-range keys, and an axis or input used twice, are all
/// reported at once in one plant::ConfigError ("Galil configuration").
GalilConfig ParseGalilConfig(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<std::string>& overrides = {});
GalilConfig LoadGalilConfig(const std::filesystem::path& path,
                            const std::vector<std::string>& overrides = {});

/// "galil://HOST[:PORT]" (kurmetd's --robot) into config's host and TCP port (the UDP port
/// stays the configuration's); a bad URL is a problem naming the allowed form.
Result<bool> ApplyGalilUrl(const std::string& url, GalilConfig* config);

/// The shipped configuration, relative to the configs directory.
inline constexpr char kGalilConfigFile[] = "galil.yaml";
/// kGalilConfigFile in the configs directory (plant/config_location.hpp).
std::filesystem::path DefaultGalilConfigPath(const std::filesystem::path& config_dir_flag = {});

}  // namespace kurmet::galil
