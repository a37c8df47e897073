// The Galil link's configuration (galil/galil_config.hpp, configs/galil.yaml): the shipped
// file loads with the values it states, and every class of bad input is one
// plant::ConfigError listing every problem, each naming the key and its allowed range.
#include "galil/galil_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "plant/plant_config.hpp"

namespace kurmet::galil {
namespace {

std::string ShippedGalilText() {
  std::ifstream in(DefaultGalilConfigPath());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The shipped text with the first occurrence of from (which must be there) replaced.
std::string ShippedWith(const std::string& from, const std::string& to) {
  std::string text = ShippedGalilText();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test set-up: '" << from << "' not in configs/galil.yaml";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::vector<std::string> GalilProblems(const std::string& text,
                                       const std::vector<std::string>& overrides = {}) {
  try {
    ParseGalilConfig(text, "galil.yaml", overrides);
  } catch (const plant::ConfigError& e) {
    return e.problems();
  }
  return {};
}

/// The one problem of a text with one mistake.
std::string OnlyGalilProblem(const std::string& text,
                             const std::vector<std::string>& overrides = {}) {
  const std::vector<std::string> problems = GalilProblems(text, overrides);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_EQ(problems.size(), 1u) << all;
  return problems.empty() ? "" : problems.front();
}

TEST(GalilConfig, ShippedFileLoads) {
  const GalilConfig c = LoadGalilConfig(DefaultGalilConfigPath());
  EXPECT_EQ(c.host, "127.0.0.1");
  EXPECT_EQ(c.tcp_port, 23);
  EXPECT_EQ(c.udp_port, 60007);
  EXPECT_EQ(c.motor_axis, (std::array<int, 4>{0, 1, 2, 3}));
  EXPECT_EQ(c.motor_counts_per_rev, 2000.0);
  EXPECT_EQ(c.boom_yaw.axis, 0);
  EXPECT_EQ(c.boom_pitch.axis, 1);
  EXPECT_EQ(c.torso.axis, 2);
  EXPECT_DOUBLE_EQ(c.boom_pitch.zero_rad, std::numbers::pi / 2);
  EXPECT_EQ(c.boom_yaw.counts_per_rev, 10000.0);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_EQ(c.potentiometers[j].analog_input, static_cast<int>(j) + 1);
    EXPECT_EQ(c.potentiometers[j].v_per_rad, 1.0);
  }
  EXPECT_EQ(c.foot_switches[0].digital_input, 1);
  EXPECT_EQ(c.foot_switches[1].digital_input, 2);
  EXPECT_TRUE(c.foot_switches[0].active_high);
  EXPECT_EQ(c.servo.kp, 61.75);
  EXPECT_EQ(c.servo.kd, 843.5);
  EXPECT_EQ(c.servo.torque_limit_v, 6.0);
  EXPECT_EQ(c.servo.peak_torque_limit_v, 9.99);
  EXPECT_EQ(c.servo.error_limit_counts, 16384);
  EXPECT_EQ(c.sample_time_tm, 500.0);
  EXPECT_EQ(c.contour_dt, 1);
  // TM 500: 488.28125 µs a sample; DT 1: 976.5625 µs a segment.
  EXPECT_DOUBLE_EQ(SampleTimeSeconds(c), 488.28125e-6);
  EXPECT_DOUBLE_EQ(ContourSegmentSeconds(c), 976.5625e-6);
}

TEST(GalilConfig, MissingKeyNamesItAndWhatItExpects) {
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("  kd: 843.5", "")),
            "galil.yaml: servo.kd: missing (expected a number, allowed range [0, 4095.875])");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("    right_thigh: A\n", "")),
            "galil.yaml: motors.axis.right_thigh: missing (expected an axis letter, one of A, "
            "B, C, D)");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("  host: 127.0.0.1", "")),
            "galil.yaml: connection.host: missing (expected a host name or IP address: 1 to 253 "
            "letters, digits, '.', '-', '_' or ':')");
}

TEST(GalilConfig, OutOfRangeValueNamesTheKeyAndTheRange) {
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("kp: 61.75", "kp: 2000")),
            "galil.yaml: servo.kp: 2000 is outside the allowed range [0, 1023.875]");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("tcp_port: 23", "tcp_port: 0")),
            "galil.yaml: connection.tcp_port: 0 is outside the allowed range [1, 65535]");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("analog_input: 3", "analog_input: 5")),
            "galil.yaml: potentiometers.left_hip.analog_input: 5 is outside the allowed range "
            "[1, 4]");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("dt: 1", "dt: 9")),
            "galil.yaml: contour.dt: 9 is outside the allowed range [1, 8]");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("torque_limit_v: 6.0", "torque_limit_v: 12")),
            "galil.yaml: servo.torque_limit_v: 12 is outside the allowed range [0, 9.998]");
  EXPECT_EQ(
      OnlyGalilProblem(ShippedWith("peak_torque_limit_v: 9.99", "peak_torque_limit_v: 9.998")),
      "galil.yaml: servo.peak_torque_limit_v: 9.998 is outside the allowed range [0, 9.99]");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("sample_time_tm: 500", "sample_time_tm: 510")),
            "galil.yaml: servo.sample_time_tm: 510 is not a multiple of 31.25 (allowed range "
            "[125, 20000] in steps of 31.25)");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("right_thigh: A", "right_thigh: E")),
            "galil.yaml: motors.axis.right_thigh: expected an axis letter, one of A, B, C, D");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("right_thigh: A", "right_thigh: a")),
            "galil.yaml: motors.axis.right_thigh: expected an axis letter, one of A, B, C, D");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("host: 127.0.0.1", "host: \"robot lab\"")),
            "galil.yaml: connection.host: expected a host name or IP address: 1 to 253 letters, "
            "digits, '.', '-', '_' or ':'");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("active_high: true", "active_high: maybe")),
            "galil.yaml: foot_switches.right.active_high: expected true or false");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("error_limit_counts: 16384", "error_limit_counts: 1.5")),
            "galil.yaml: servo.error_limit_counts: expected an integer, allowed range [1, "
            "2147483647]");
}

TEST(GalilConfig, AxisOrInputUsedTwice) {
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("left_shank: D", "left_shank: A")),
            "galil.yaml: motors.axis.left_shank: axis A is also motors.axis.right_thigh's; each "
            "motor needs its own axis, one of A, B, C, D");
  // The torso's encoder on boom pitch's axis (the first "axis: C" is the torso's).
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("axis: C", "axis: B")),
            "galil.yaml: auxiliary_encoders.torso.axis: axis B is also "
            "auxiliary_encoders.boom_pitch.axis's; each encoder needs its own axis' auxiliary "
            "input, one of A, B, C, D");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("analog_input: 4", "analog_input: 1")),
            "galil.yaml: potentiometers.left_knee.analog_input: input 1 is also "
            "potentiometers.right_hip.analog_input's; each potentiometer needs its own analog "
            "input, allowed range [1, 4]");
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("digital_input: 2", "digital_input: 1")),
            "galil.yaml: foot_switches.left.digital_input: input 1 is also "
            "foot_switches.right.digital_input's; each foot switch needs its own digital input, "
            "allowed range [1, 8]");
  // A motor axis that is itself invalid is reported once, not again as a duplicate.
  EXPECT_EQ(OnlyGalilProblem(ShippedWith("left_shank: D", "left_shank: 7")),
            "galil.yaml: motors.axis.left_shank: expected an axis letter, one of A, B, C, D");
}

TEST(GalilConfig, EveryProblemAtOnce) {
  std::string text = ShippedWith("kp: 61.75", "kp: -1");
  text.replace(text.find("left_thigh: C"), 13, "left_thigh: B");
  text.replace(text.find("udp_port: 60007"), 15, "udp_port: 70000");
  text += "extra_group:\n  surprise: 1\n";
  const std::vector<std::string> problems = GalilProblems(text);
  ASSERT_EQ(problems.size(), 4u);
  auto has = [&](const std::string& start) {
    for (const auto& p : problems) {
      if (p.rfind("galil.yaml: " + start, 0) == 0) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("servo.kp: -1 is outside the allowed range [0, 1023.875]"));
  EXPECT_TRUE(has("motors.axis.left_thigh: axis B is also motors.axis.right_shank's"));
  EXPECT_TRUE(has("connection.udp_port: 70000 is outside the allowed range [1, 65535]"));
  EXPECT_TRUE(has("extra_group.surprise: unknown key"));
  try {
    ParseGalilConfig(text, "galil.yaml");
    FAIL() << "loaded";
  } catch (const plant::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("invalid Galil configuration:", 0), 0u) << e.what();
  }
}

TEST(GalilConfig, Overrides) {
  const GalilConfig c = ParseGalilConfig(ShippedGalilText(), "galil.yaml",
                                         {"connection.host=10.0.0.40", "servo.kp=10.5",
                                          "motors.axis.right_thigh=D", "motors.axis.left_shank=A"});
  EXPECT_EQ(c.host, "10.0.0.40");
  EXPECT_EQ(c.servo.kp, 10.5);
  EXPECT_EQ(c.motor_axis, (std::array<int, 4>{3, 1, 2, 0}));
  EXPECT_EQ(OnlyGalilProblem(ShippedGalilText(), {"servo.kq=1"}),
            "galil.yaml: --galil-set servo.kq: unknown key");
  EXPECT_EQ(OnlyGalilProblem(ShippedGalilText(), {"servo.kp"}),
            "galil.yaml: --galil-set servo.kp: expected dotted.key=value");
}

// The motors' keys are kMotorNames, the names the link's messages use.
TEST(GalilConfig, MotorKeysAreTheMotorNames) {
  const std::array<std::string, 4> axes = {"A", "B", "C", "D"};
  for (std::size_t m = 0; m < kMotorNames.size(); ++m) {
    const std::string key = std::string("motors.axis.") + kMotorNames[m];
    EXPECT_EQ(OnlyGalilProblem(
                  ShippedWith("    " + std::string(kMotorNames[m]) + ": " + axes[m] + "\n", "")),
              "galil.yaml: " + key + ": missing (expected an axis letter, one of A, B, C, D)");
  }
}

TEST(GalilConfig, NotYamlOrNotAFile) {
  EXPECT_THROW(ParseGalilConfig("servo: [1, 2", "galil.yaml"), plant::ConfigError);
  EXPECT_THROW(LoadGalilConfig("/nonexistent/galil.yaml"), plant::ConfigError);
}

}  // namespace
}  // namespace kurmet::galil
