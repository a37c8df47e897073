#include "galil/galil_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "galil/number_format.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/yaml_fields.hpp"

namespace kurmet::galil {
namespace {

using plant::Range;

constexpr char kGalilConfigWhat[] = "Galil configuration";
constexpr char kGalilOverrideOption[] = "--galil-set";
constexpr char kAxisExpected[] = "an axis letter, one of A, B, C, D";
constexpr char kHostExpected[] =
    "a host name or IP address: 1 to 253 letters, digits, '.', '-', '_' or ':'";
constexpr std::size_t kMaxHostLength = 253;

constexpr Range kPortRange{1, 65535};
constexpr Range kCountsPerRevRange{1.0, 1e9};
constexpr Range kZeroAngleRange_rad{-100.0, 100.0};
// The analog fields of the axis blocks A-D are @AN[1..4]; the DMC-4040 has 8 digital inputs.
constexpr Range kAnalogInputRange{1, kNumAxes};
constexpr Range kDigitalInputRange{1, 8};
constexpr Range kVoltsPerRadRange{1e-3, 100.0};
constexpr Range kOffsetRange_v{-10.0, 10.0};  // the ±10 V input range (AQ 2)
// The link's host-side choices: a queue within the 511-segment buffer (galil.md §2.5) and
// short enough to keep the setpoints' latency small; timeouts long enough for a loaded host.
constexpr Range kBufferedSegmentsRange{1, 64};
constexpr Range kWatchdogSamplesRange{1, 1000};
constexpr Range kTimeoutRange_s{0.01, 60.0};
constexpr Range kLoopTimeoutRange_s{0.002, 1.0};
constexpr Range kPrepareSpeedRange_rad_s{0.1, 50.0};
constexpr Range kJointMarginRange_rad{0.0, 1.0};
constexpr Range kOverspeedFactorRange{1.0, 3.0};
// TM: at least 125 for 3-4 axes, in steps of 1/32768 s = 31.25 units (galil.md §2.3).
constexpr double kSampleTimeStepTm = 31.25;

constexpr const char* kPotentiometerNames[4] = {"right_hip", "right_knee", "left_hip", "left_knee"};
constexpr const char* kFootNames[2] = {"right", "left"};

/// Every key once, with its allowed range: the loader and the override check walk this.
template <class Visitor>
void VisitGalilConfig(GalilConfig& c, Visitor& v) {
  v.Host("connection.host", c.host);
  v.Integer("connection.tcp_port", c.tcp_port, kPortRange, "galil.md §1.1: 23");
  v.Integer("connection.udp_port", c.udp_port, kPortRange, "galil.md §1.1: 60007");
  v.Scalar("motors.encoder_counts_per_rev", c.motor_counts_per_rev, kCountsPerRevRange,
           "motor encoders");
  for (int m = 0; m < plant::kNumMotors; ++m) {
    v.Axis(std::string("motors.axis.") + kMotorNames[m], c.motor_axis[m]);
  }
  for (auto [name, e] : {std::pair<const char*, AuxEncoderConfig*>{"boom_yaw", &c.boom_yaw},
                         {"boom_pitch", &c.boom_pitch},
                         {"torso", &c.torso}}) {
    const std::string key = std::string("auxiliary_encoders.") + name;
    v.Axis(key + ".axis", e->axis);
    v.Scalar(key + ".counts_per_rev", e->counts_per_rev, kCountsPerRevRange, "aux encoder");
    v.Scalar(key + ".zero_rad", e->zero_rad, kZeroAngleRange_rad, "angle at count 0");
  }
  for (std::size_t j = 0; j < c.potentiometers.size(); ++j) {
    const std::string key = std::string("potentiometers.") + kPotentiometerNames[j];
    PotentiometerConfig& p = c.potentiometers[j];
    v.Integer(key + ".analog_input", p.analog_input, kAnalogInputRange, "@AN[n]");
    v.Scalar(key + ".v_per_rad", p.v_per_rad, kVoltsPerRadRange, "potentiometer gain");
    v.Scalar(key + ".offset_v", p.offset_v, kOffsetRange_v, "volts at 0 rad");
  }
  for (std::size_t f = 0; f < c.foot_switches.size(); ++f) {
    const std::string key = std::string("foot_switches.") + kFootNames[f];
    v.Integer(key + ".digital_input", c.foot_switches[f].digital_input, kDigitalInputRange,
              "@IN[n]");
    v.Flag(key + ".active_high", c.foot_switches[f].active_high, "contact when @IN reads 1");
  }
  v.Scalar("servo.kp", c.servo.kp, kProportionalGainArg.range, "KP");
  v.Scalar("servo.kd", c.servo.kd, kDerivativeGainArg.range, "KD");
  v.Scalar("servo.ki", c.servo.ki, kIntegratorGainArg.range, "KI");
  v.Scalar("servo.torque_limit_v", c.servo.torque_limit_v, kTorqueLimitArg.range, "TL");
  v.Scalar("servo.peak_torque_limit_v", c.servo.peak_torque_limit_v, kPeakTorqueLimitArg.range,
           "TK");
  v.Integer("servo.error_limit_counts", c.servo.error_limit_counts, kErrorLimitArg.range, "ER");
  v.Scalar("servo.sample_time_tm", c.sample_time_tm, kSampleTimeArg.range, "TM");
  v.Integer("contour.dt", c.contour_dt, kContourTimeArg.range, "DT");
  v.Integer("link.buffered_segments", c.link.buffered_segments, kBufferedSegmentsRange,
            "segments queued ahead");
  v.Integer("link.watchdog_samples", c.link.watchdog_samples, kWatchdogSamplesRange,
            "kwdog: samples starved before the motors go off");
  v.Scalar("link.connect_timeout_s", c.link.connect_timeout_s, kTimeoutRange_s, "TCP connect");
  v.Scalar("link.setup_timeout_s", c.link.setup_timeout_s, kTimeoutRange_s, "replies at set-up");
  v.Scalar("link.loop_timeout_s", c.link.loop_timeout_s, kLoopTimeoutRange_s,
           "replies and records in the control loop");
  v.Scalar("link.prepare_motor_speed_rad_s", c.link.prepare_motor_speed_rad_s,
           kPrepareSpeedRange_rad_s, "motor side, to the start pose");
  v.Scalar("link.joint_limit_margin_rad", c.link.joint_limit_margin_rad, kJointMarginRange_rad,
           "beyond the hard stops");
  v.Scalar("link.motor_overspeed_factor", c.link.motor_overspeed_factor, kOverspeedFactorRange,
           "times the no-load speed");
}

/// Collects the known keys (for the overrides) without reading anything.
struct GalilKeyLister {
  std::set<std::string> keys;
  void Host(const std::string& k, std::string&) { keys.insert(k); }
  void Axis(const std::string& k, int&) { keys.insert(k); }
  void Scalar(const std::string& k, double&, Range, const char*) { keys.insert(k); }
  void Integer(const std::string& k, int&, Range, const char*) { keys.insert(k); }
  void Flag(const std::string& k, bool&, const char*) { keys.insert(k); }
};

bool IsHostCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '-' || c == '_' || c == ':';
}

/// The plant's reader for the numbers and flags, and the axis letters and the host here.
class GalilFieldReader {
 public:
  GalilFieldReader(const std::map<std::string, YAML::Node>& values,
                   std::vector<std::string>& problems)
      : values_(values), problems_(problems), numbers_(values, problems) {}

  void Scalar(const std::string& k, double& out, Range r, const char* doc) {
    numbers_.Scalar(k, out, r, doc);
  }
  void Integer(const std::string& k, int& out, Range r, const char* doc) {
    numbers_.Integer(k, out, r, doc);
  }
  void Flag(const std::string& k, bool& out, const char* doc) { numbers_.Flag(k, out, doc); }

  void Axis(const std::string& key, int& out) {
    const std::string text = Text(key, kAxisExpected);
    if (bad_.contains(key)) return;
    if (text.size() != 1 || text[0] < 'A' || text[0] >= 'A' + kNumAxes) {
      Bad(key, kAxisExpected);
      return;
    }
    out = text[0] - 'A';
  }

  void Host(const std::string& key, std::string& out) {
    const std::string text = Text(key, kHostExpected);
    if (bad_.contains(key)) return;
    bool valid = !text.empty() && text.size() <= kMaxHostLength;
    for (char c : text) valid = valid && IsHostCharacter(c);
    if (!valid) {
      Bad(key, kHostExpected);
      return;
    }
    out = text;
  }

  bool used(const std::string& key) const {
    return used_.contains(key) || numbers_.used().contains(key);
  }
  bool bad(const std::string& key) const {
    return bad_.contains(key) || numbers_.bad().contains(key);
  }

 private:
  /// The key's scalar text; a missing key or one that is not a scalar is recorded bad.
  std::string Text(const std::string& key, const char* expected) {
    used_.insert(key);
    const auto it = values_.find(key);
    if (it == values_.end()) {
      problems_.push_back(key + ": missing (expected " + expected + ")");
      bad_.insert(key);
      return {};
    }
    if (!it->second.IsScalar()) {
      Bad(key, expected);
      return {};
    }
    return it->second.Scalar();
  }

  void Bad(const std::string& key, const char* expected) {
    problems_.push_back(key + ": expected " + expected);
    bad_.insert(key);
  }

  const std::map<std::string, YAML::Node>& values_;
  std::vector<std::string>& problems_;
  plant::YamlFieldReader numbers_;
  std::set<std::string> used_;
  std::set<std::string> bad_;
};

/// Each of keys names a distinct value (an axis, an input): a value used twice is a problem
/// naming the later key, the value and the key that has it first.
template <class Describe>
void CheckDistinct(const std::vector<std::pair<std::string, int>>& keyed_values,
                   const GalilFieldReader& reader, const std::string& what, Describe describe,
                   std::vector<std::string>& problems) {
  std::map<int, std::string> first_key;
  for (const auto& [key, value] : keyed_values) {
    if (reader.bad(key)) continue;
    const auto [it, inserted] = first_key.emplace(value, key);
    if (!inserted) {
      problems.push_back(key + ": " + describe(value) + " is also " + it->second + "'s; " + what);
    }
  }
}

void CheckGalilConfig(const GalilConfig& c, const GalilFieldReader& reader,
                      std::vector<std::string>& problems) {
  auto axis_text = [](int axis) { return std::string("axis ") + AxisLetter(axis); };
  auto input_text = [](int input) { return "input " + std::to_string(input); };

  std::vector<std::pair<std::string, int>> motors;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    motors.emplace_back(std::string("motors.axis.") + kMotorNames[m], c.motor_axis[m]);
  }
  CheckDistinct(motors, reader, "each motor needs its own axis, one of A, B, C, D", axis_text,
                problems);

  CheckDistinct({{"auxiliary_encoders.boom_yaw.axis", c.boom_yaw.axis},
                 {"auxiliary_encoders.boom_pitch.axis", c.boom_pitch.axis},
                 {"auxiliary_encoders.torso.axis", c.torso.axis}},
                reader, "each encoder needs its own axis' auxiliary input, one of A, B, C, D",
                axis_text, problems);

  std::vector<std::pair<std::string, int>> analog;
  for (std::size_t j = 0; j < c.potentiometers.size(); ++j) {
    analog.emplace_back(std::string("potentiometers.") + kPotentiometerNames[j] + ".analog_input",
                        c.potentiometers[j].analog_input);
  }
  CheckDistinct(analog, reader,
                "each potentiometer needs its own analog input, allowed range " +
                    plant::RangeText(kAnalogInputRange),
                input_text, problems);

  std::vector<std::pair<std::string, int>> digital;
  for (std::size_t f = 0; f < c.foot_switches.size(); ++f) {
    digital.emplace_back(std::string("foot_switches.") + kFootNames[f] + ".digital_input",
                         c.foot_switches[f].digital_input);
  }
  CheckDistinct(digital, reader,
                "each foot switch needs its own digital input, allowed range " +
                    plant::RangeText(kDigitalInputRange),
                input_text, problems);

  const std::string tm_key = "servo.sample_time_tm";
  if (!reader.bad(tm_key)) {
    const double steps = c.sample_time_tm / kSampleTimeStepTm;
    if (steps != std::round(steps)) {
      problems.push_back(tm_key + ": " + FormatGalilNumber(c.sample_time_tm, 4) +
                         " is not a multiple of 31.25 (allowed range " +
                         plant::RangeText(kSampleTimeArg.range) + " in steps of 31.25)");
    }
  }
}

}  // namespace

double SampleTimeSeconds(const GalilConfig& config) {
  return config.sample_time_tm / 1024.0e3;
}

double ContourSegmentSeconds(const GalilConfig& config) {
  return std::ldexp(SampleTimeSeconds(config), config.contour_dt);
}

char AxisLetter(int axis) {
  return static_cast<char>('A' + axis);
}

GalilConfig ParseGalilConfig(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<std::string>& overrides) {
  const YAML::Node root = plant::ParseConfigYaml(yaml_text, source_name, kGalilConfigWhat);
  std::vector<std::string> problems;
  std::map<std::string, YAML::Node> flat;
  plant::FlattenYaml(root, "", flat, problems);
  GalilConfig config;
  GalilKeyLister lister;
  VisitGalilConfig(config, lister);
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      problems.push_back(std::string(kGalilOverrideOption) + " " + o +
                         ": expected dotted.key=value");
      continue;
    }
    const std::string key = o.substr(0, eq);
    if (!lister.keys.contains(key)) {
      problems.push_back(std::string(kGalilOverrideOption) + " " + key + ": unknown key");
      continue;
    }
    try {
      flat[key] = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      problems.push_back(std::string(kGalilOverrideOption) + " " + key +
                         ": value is not valid YAML: " + e.what());
    }
  }
  GalilFieldReader reader(flat, problems);
  VisitGalilConfig(config, reader);
  for (const auto& kv : flat) {
    if (!reader.used(kv.first)) problems.push_back(kv.first + ": unknown key");
  }
  CheckGalilConfig(config, reader, problems);
  if (!problems.empty()) {
    for (auto& p : problems) p = source_name + ": " + p;
    throw plant::ConfigError(std::move(problems), kGalilConfigWhat);
  }
  return config;
}

GalilConfig LoadGalilConfig(const std::filesystem::path& path,
                            const std::vector<std::string>& overrides) {
  return ParseGalilConfig(plant::ReadConfigText(path, kGalilConfigWhat), path.string(), overrides);
}

std::filesystem::path DefaultGalilConfigPath(const std::filesystem::path& config_dir_flag) {
  return plant::FindConfigFile(kGalilConfigFile, config_dir_flag);
}

Result<bool> ApplyGalilUrl(const std::string& url, galil::GalilConfig* config) {
  using R = Result<bool>;
  static constexpr std::string_view kScheme = "galil://";
  const std::string allowed = "allowed: galil://HOST or galil://HOST:PORT (PORT 1-65535)";
  if (url.rfind(kScheme, 0) != 0) return R::Problem("--robot " + url + ": " + allowed);
  std::string rest = url.substr(kScheme.size());
  std::string host = rest;
  int port = config->tcp_port;
  if (const std::size_t colon = rest.rfind(':');
      colon != std::string::npos && rest.find(']') == std::string::npos) {
    host = rest.substr(0, colon);
    const std::string digits = rest.substr(colon + 1);
    if (digits.empty() || digits.size() > 5 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      return R::Problem("--robot " + url + ": bad port; " + allowed);
    }
    port = std::stoi(digits);
    if (port < 1 || port > 65535) return R::Problem("--robot " + url + ": bad port; " + allowed);
  }
  if (host.empty() || host.size() > 253 ||
      host.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-_") !=
          std::string::npos) {
    return R::Problem("--robot " + url + ": bad host; " + allowed);
  }
  config->host = host;
  config->tcp_port = port;
  return true;
}

}  // namespace kurmet::galil
