// Plant configuration: the nominal file loads, and every class of bad input is a ConfigError
// whose message names the key and, where it applies, the allowed range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_parameters.hpp"
#include "plant/yaml_fields.hpp"

namespace kurmet::plant {
namespace {

std::string NominalText() {
  std::ifstream in(DefaultPlantConfigPath());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test set-up: '" << from << "' not in the nominal file";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// The allowed range the parameter table gives a key (independent of the loader's messages).
struct RangeFinder {
  std::string key;
  std::optional<Range> found;
  void Scalar(const std::string& k, double&, Range r, const char*) { Take(k, r); }
  void Integer(const std::string& k, int&, Range r, const char*) { Take(k, r); }
  void Vector(const std::string& k, Vec3Param&, Range r, const char*) { Take(k, r); }
  void Take(const std::string& k, Range r) {
    if (k == key) found = r;
  }
};

Range RangeOf(const std::string& key) {
  PlantParameters p;
  RangeFinder f{key, std::nullopt};
  VisitParameters(p, f);
  EXPECT_TRUE(f.found.has_value()) << key;
  return f.found.value_or(Range{0, 0});
}

/// A range bound as messages show it: up to 10 significant digits.
std::string MessageNum(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

/// Parses and returns the problems (empty if it loaded).
std::vector<std::string> Problems(const std::string& text,
                                  const std::vector<std::string>& overrides = {}) {
  try {
    ParsePlantParameters(text, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

/// The single problem message expected from one bad input.
std::string OnlyProblem(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const auto problems = Problems(text, overrides);
  EXPECT_EQ(problems.size(), 1u);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  return all;
}

void ExpectNamesKeyAndRange(const std::string& message, const std::string& key) {
  const Range r = RangeOf(key);
  EXPECT_NE(message.find(key), std::string::npos) << message;
  EXPECT_NE(message.find("[" + MessageNum(r.min) + ", " + MessageNum(r.max) + "]"),
            std::string::npos)
      << "range [" << MessageNum(r.min) << ", " << MessageNum(r.max) << "] not in: " << message;
}

/// Every value of a parameter set by key, vector components as key[i], with the table the
/// parameter list cites for it.
struct ValueCollector {
  std::map<std::string, double> value;
  std::map<std::string, std::string> source;
  void Scalar(const std::string& k, double& v, Range, const char* doc) { Take(k, v, doc); }
  void Integer(const std::string& k, int& v, Range, const char* doc) { Take(k, v, doc); }
  void Vector(const std::string& k, Vec3Param& v, Range, const char* doc) {
    for (int i = 0; i < 3; ++i) Take(k + "[" + std::to_string(i) + "]", v[i], doc);
  }
  void Take(const std::string& k, double v, const char* doc) {
    value[k] = v;
    source[k] = doc;
  }
};

struct ThesisValue {
  const char* key;
  double value;
  const char* table;
};

// Appendix A of the thesis, table by table, as printed (NOTES.md's one correction marked).
const std::vector<ThesisValue> kAppendixA = {
    {"boom.boom2.mass_kg", 2.70, "Table A.1"},
    {"torso.mass_kg", 12.1, "Table A.1"},
    {"legs.thigh_mass_kg", 0.81, "Table A.1"},
    {"legs.shank.mass_kg", 0.63, "Table A.1"},
    {"boom.boom2.com_m[0]", 0.00, "Table A.2"},
    {"boom.boom2.com_m[1]", -1.0, "Table A.2"},
    {"boom.boom2.com_m[2]", 0.00, "Table A.2"},
    {"torso.com_m[0]", 0.138, "Table A.2"},
    {"torso.com_m[1]", 0.0008, "Table A.2"},
    {"torso.com_m[2]", 0.0849, "Table A.2"},
    {"legs.right_thigh_com_m[0]", 0.0784, "Table A.2"},
    {"legs.right_thigh_com_m[1]", -0.0001, "Table A.2"},
    {"legs.right_thigh_com_m[2]", -0.0037, "Table A.2"},
    {"legs.left_thigh_com_m[0]", 0.0784, "Table A.2"},
    {"legs.left_thigh_com_m[1]", -0.0001, "Table A.2"},
    {"legs.left_thigh_com_m[2]", 0.0015, "Table A.2"},
    {"legs.shank.com_m[0]", 0.0964, "Table A.2"},
    {"legs.shank.com_m[1]", -0.0003, "Table A.2"},
    {"legs.shank.com_m[2]", -0.0002, "Table A.2"},
    {"boom.boom2.inertia_kg_m2.xx", 3.60, "Table A.3"},
    {"boom.boom2.inertia_kg_m2.yy", 4.10e-3, "Table A.3"},
    {"boom.boom2.inertia_kg_m2.zz", 3.60, "Table A.3"},
    {"boom.boom2.inertia_kg_m2.xy", 0.00, "Table A.3"},
    {"boom.boom2.inertia_kg_m2.xz", 0.00, "Table A.3"},
    {"boom.boom2.inertia_kg_m2.yz", 0.00, "Table A.3"},
    {"torso.inertia_kg_m2.xx", 0.218, "Table A.3"},
    {"torso.inertia_kg_m2.yy", 0.470, "Table A.3"},
    {"torso.inertia_kg_m2.zz", 0.334, "Table A.3"},
    {"torso.inertia_kg_m2.xy", 1.76e-3, "Table A.3"},
    {"torso.inertia_kg_m2.xz", 0.159, "Table A.3"},
    {"torso.inertia_kg_m2.yz", 4.82e-3, "Table A.3"},
    {"legs.thigh_inertia_kg_m2.xx", 3.90e-4, "Table A.3"},
    {"legs.thigh_inertia_kg_m2.yy", 1.27e-2, "Table A.3"},
    {"legs.thigh_inertia_kg_m2.zz", 1.27e-2, "Table A.3"},
    {"legs.thigh_inertia_kg_m2.xy", -1.60e-5, "Table A.3"},
    {"legs.thigh_inertia_kg_m2.xz", -2.10e-4, "Table A.3 (printed -2.10 x 10^4, NOTES.md)"},
    {"legs.thigh_inertia_kg_m2.yz", 0.00, "Table A.3"},
    {"legs.shank.inertia_kg_m2.xx", 2.38e-4, "Table A.3"},
    {"legs.shank.inertia_kg_m2.yy", 1.16e-2, "Table A.3"},
    {"legs.shank.inertia_kg_m2.zz", 1.16e-2, "Table A.3"},
    {"legs.shank.inertia_kg_m2.xy", -2.0e-6, "Table A.3"},
    {"legs.shank.inertia_kg_m2.xz", -1.00e-6, "Table A.3"},
    {"legs.shank.inertia_kg_m2.yz", 0.00, "Table A.3"},
    {"motor.torque_constant_nm_a", 0.0276, "Table A.4"},
    {"motor.back_emf_constant_v_s_rad", 0.0276, "Table A.4"},
    {"motor.winding_resistance_ohm", 0.386, "Table A.4"},
    {"motor.inertia_kg_m2", 4.73e-6, "Table A.4 (combined rotor and gearbox)"},
    {"motor.damping_nm_s_rad", 3.5e-6, "Table A.4 (Eq. A.2)"},
    {"gearbox.ratio", 126.0, "Table A.5"},
    {"gearbox.forward_efficiency", 0.72, "Table A.5"},
    {"gearbox.backward_efficiency", 0.55, "Table A.5"},
    {"joint_limits.hip_min_rad", -1.232, "Table A.6"},
    {"joint_limits.hip_max_rad", 1.232, "Table A.6"},
    {"joint_limits.knee_min_rad", 0.0, "Table A.6"},
    {"joint_limits.knee_max_rad", 2.175, "Table A.6"},
    {"usea.spring_stiffness_nm_rad", 30.0, "Table A.7"},
    {"usea.pretension_torque_nm", 2.0, "Table A.7"},
    {"usea.hardstop_stiffness_nm_rad", 300.0, "Table A.7"},
    {"usea.hardstop_damping_nm_s_rad2", 60.0, "Table A.7"},
    {"amplifier.peak_current_a", 20.0, "Table A.8 (AZBDC20A8, Sec. 2.2.2)"},
    {"amplifier.continuous_current_a", 12.0, "Table A.8 (AZBDC20A8)"},
    {"amplifier.peak_duration_s", 2.0, "Table A.8 (AZBDC20A8)"},
    {"supply.voltage_v", 48.0, "Table A.9 (and Table A.4's nominal voltage)"},
    {"supply.unit_peak_current_a", 13.0, "Table A.9 (one SWS600L-48)"},
    {"supply.unit_peak_power_w", 624.0, "Table A.9 (one SWS600L-48)"},
    {"supply.units_per_leg", 3.0, "Table A.9's note: two arrays of three, one per leg"},
    {"ground.normal_stiffness_n_m", 17500.0, "Table A.10"},
    {"ground.tangential_stiffness_n_m", 17500.0, "Table A.10"},
    {"ground.normal_damping_n_s_m", 250.0, "Table A.10"},
    {"ground.tangential_damping_n_s_m", 250.0, "Table A.10"},
    {"ground.static_friction", 0.4, "Table A.10"},
    {"ground.kinetic_friction", 0.3, "Table A.10"},
};

// The geometry and timing of Table 2.1 and Secs. 2.2.1-2.2.2 (NOTES.md: L = 2.08 m).
const std::vector<ThesisValue> kChapter2 = {
    {"boom.pivot_height_m", 0.5, "Table 2.1 Boom1 d"},
    {"boom.pivot_to_torso_frame_m", 2.08, "Table 2.1 Torso d"},
    {"legs.zscrew_offset_m", 0.09, "Table 2.1 ZScrew d"},
    {"legs.hip_offset_m", 0.09, "Table 2.1 thigh d"},
    {"legs.thigh_length_m", 0.25, "Sec. 2.2.1"},
    {"legs.shank_length_m", 0.25, "Sec. 2.2.1"},
    {"torso.width_m", 0.18, "Sec. 2.2.1"},
    {"torso.locked_pitch_rad", 0.0, "Sec. 2.2.1"},
    {"sensors.adc_bits", 12.0, "Sec. 2.2.2"},
    {"integration.control_period_s", 0.001, "Sec. 2.2.2"},
    {"position_loop.servo_period_s", 0.001, "App. B"},
};

ValueCollector NominalValues() {
  PlantParameters p = LoadPlantParameters(DefaultPlantConfigPath());
  ValueCollector c;
  VisitParameters(p, c);
  return c;
}

TEST(PlantConfig, EveryAppendixAValueMatchesItsTable) {
  const ValueCollector nominal = NominalValues();
  std::set<std::string> pinned;
  for (const auto* list : {&kAppendixA, &kChapter2}) {
    for (const ThesisValue& t : *list) {
      ASSERT_TRUE(nominal.value.count(t.key)) << t.key << " is no parameter";
      EXPECT_EQ(nominal.value.at(t.key), t.value) << t.key << ", " << t.table;
      pinned.insert(t.key);
    }
  }
  // Every parameter the list attributes to an Appendix A table is pinned above.
  for (const auto& [key, doc] : nominal.source) {
    if (doc.find("A.") != std::string::npos) {
      EXPECT_TRUE(pinned.count(key)) << key << " (" << doc << ") is not pinned to its table";
    }
  }
}

TEST(PlantConfig, AppendixAIsConsistentWithItself) {
  const PlantParameters p = LoadPlantParameters(DefaultPlantConfigPath());
  // Table A.1: "Total Biped 14.98 kg" is the torso and two legs.
  EXPECT_NEAR(p.torso.link.mass_kg + 2.0 * (p.legs.thigh_mass_kg + p.legs.shank.mass_kg), 14.98,
              1e-12);
  // Table A.4: k_b = 0.00289 V/rpm = 0.0276 V s/rad, to the table's three digits.
  EXPECT_NEAR(p.motor.back_emf_constant_v_s_rad, 0.00289 * 60.0 / (2.0 * std::numbers::pi), 0.5e-4);
  // Tables A.4-A.5: J_m is the rotor (3.33e-6 kg m^2) plus the gearbox (1.4e-6).
  EXPECT_NEAR(p.motor.inertia_kg_m2, 3.33e-6 + 1.4e-6, 1e-15);
  EXPECT_TRUE(CheckPlantParameters(p).empty());
  EXPECT_NO_THROW(BuildPlantModel(p));
}

TEST(PlantConfig, OverrideIsApplied) {
  const PlantParameters p = LoadPlantParameters(
      DefaultPlantConfigPath(), {"ground.kinetic_friction=0.2", "legs.shank.com_m=[0.1, 0, 0]"});
  EXPECT_EQ(p.ground.kinetic_friction, 0.2);
  EXPECT_EQ(p.legs.shank.com_m[0], 0.1);
}

TEST(PlantConfig, MissingFileIsAConfigError) {
  try {
    LoadPlantParameters("/nonexistent/kurmet.yaml");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/kurmet.yaml"), std::string::npos);
  }
}

TEST(PlantConfig, UnknownKeyInFile) {
  const std::string text = Replace(NominalText(), "  kinetic_friction: 0.3",
                                   "  kinetic_friction: 0.3\n  friction_model: 2");
  const std::string m = OnlyProblem(text);
  EXPECT_NE(m.find("ground.friction_model"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

TEST(PlantConfig, MissingKey) {
  const std::string text = Replace(NominalText(), "  kinetic_friction: 0.3", "");
  const std::string m = OnlyProblem(text);
  EXPECT_NE(m.find("ground.kinetic_friction"), std::string::npos) << m;
  EXPECT_NE(m.find("missing"), std::string::npos) << m;
}

TEST(PlantConfig, WrongTypeScalar) {
  const std::string m = OnlyProblem(NominalText(), {"motor.inertia_kg_m2=heavy"});
  ExpectNamesKeyAndRange(m, "motor.inertia_kg_m2");
  EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
}

TEST(PlantConfig, WrongTypeInteger) {
  const std::string m = OnlyProblem(NominalText(), {"foot.contact_points=2.5"});
  ExpectNamesKeyAndRange(m, "foot.contact_points");
  EXPECT_NE(m.find("integer"), std::string::npos) << m;
}

TEST(PlantConfig, WrongTypeVector) {
  const std::string m = OnlyProblem(NominalText(), {"legs.shank.com_m=[0.1, 0]"});
  ExpectNamesKeyAndRange(m, "legs.shank.com_m");
}

TEST(PlantConfig, WrongTypeMapInsteadOfNumberInFile) {
  const std::string text = Replace(NominalText(), "gravity_m_s2: 9.81", "gravity_m_s2: {x: 9.81}");
  const auto problems = Problems(text);
  ASSERT_FALSE(problems.empty());
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  // The map flattens into an unknown key; the real key is then missing. Both must be named.
  EXPECT_NE(all.find("gravity_m_s2"), std::string::npos) << all;
}

TEST(PlantConfig, OutOfRangeValue) {
  const std::string m = OnlyProblem(NominalText(), {"usea.spring_stiffness_nm_rad=-5"});
  ExpectNamesKeyAndRange(m, "usea.spring_stiffness_nm_rad");
  EXPECT_NE(m.find("-5"), std::string::npos) << m;
}

// A range shows its bounds as they are, up to 10 significant digits: the stream's default 6
// would show [0, 1023.88] for [0, 1023.875] (a bound the range itself rejects).
TEST(PlantConfig, RangeTextShowsTheBounds) {
  EXPECT_EQ(RangeText({0.0, 1023.875}), "[0, 1023.875]");
  EXPECT_EQ(RangeText({1.0, 2147483647.0}), "[1, 2147483647]");
  EXPECT_EQ(RangeText({0.0, 1e6}), "[0, 1000000]");
  EXPECT_EQ(RangeText({0.001, 2.0}), "[0.001, 2]");
  EXPECT_EQ(RangeText({-1.2, 1.2}), "[-1.2, 1.2]");
  EXPECT_EQ(RangeText({1e-6, 1.5707963267948966}), "[1e-06, 1.570796327]");
}

TEST(PlantConfig, OutOfRangeVectorComponent) {
  const std::string m = OnlyProblem(NominalText(), {"legs.shank.com_m=[0.1, 7, 0]"});
  ExpectNamesKeyAndRange(m, "legs.shank.com_m");
}

TEST(PlantConfig, OutOfRangeInteger) {
  const std::string m = OnlyProblem(NominalText(), {"foot.contact_points=40"});
  ExpectNamesKeyAndRange(m, "foot.contact_points");
}

TEST(PlantConfig, NanValue) {
  const std::string m = OnlyProblem(NominalText(), {"gravity_m_s2=.nan"});
  ExpectNamesKeyAndRange(m, "gravity_m_s2");
}

TEST(PlantConfig, NanValueInFile) {
  const std::string text = Replace(NominalText(), "voltage_v: 48.0", "voltage_v: .nan");
  const std::string m = OnlyProblem(text);
  ExpectNamesKeyAndRange(m, "supply.voltage_v");
}

TEST(PlantConfig, InfiniteValue) {
  const std::string m = OnlyProblem(NominalText(), {"ground.normal_stiffness_n_m=.inf"});
  ExpectNamesKeyAndRange(m, "ground.normal_stiffness_n_m");
}

TEST(PlantConfig, BadOverrideSyntax) {
  for (const std::string bad : {"gravity_m_s2", "=9.81"}) {
    const std::string m = OnlyProblem(NominalText(), {bad});
    EXPECT_NE(m.find(bad), std::string::npos) << m;
    EXPECT_NE(m.find("dotted.key=value"), std::string::npos) << m;
  }
}

TEST(PlantConfig, BadOverrideValueYaml) {
  const std::string m = OnlyProblem(NominalText(), {"gravity_m_s2=[1, 2"});
  EXPECT_NE(m.find("gravity_m_s2"), std::string::npos) << m;
}

TEST(PlantConfig, UnknownOverrideKey) {
  const std::string m = OnlyProblem(NominalText(), {"ground.mu=0.3"});
  EXPECT_NE(m.find("ground.mu"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

TEST(PlantConfig, KineticAboveStaticFriction) {
  const std::string m = OnlyProblem(NominalText(), {"ground.kinetic_friction=0.5"});
  EXPECT_NE(m.find("ground.kinetic_friction"), std::string::npos) << m;
  EXPECT_NE(m.find("ground.static_friction"), std::string::npos) << m;
}

TEST(PlantConfig, ContinuousAbovePeakCurrent) {
  const std::string m = OnlyProblem(NominalText(), {"amplifier.continuous_current_a=25"});
  EXPECT_NE(m.find("amplifier.continuous_current_a"), std::string::npos) << m;
  EXPECT_NE(m.find("amplifier.peak_current_a"), std::string::npos) << m;
}

TEST(PlantConfig, InertiaProductWithWrongSign) {
  // Table A.3 torso P_xz = +0.159: with the sign flipped, the tensor about the COM
  // (parallel-axis shift by m c_x c_z = 0.142 kg m^2) has a negative principal moment, so it
  // also violates the triangle inequality; the loader must refuse it and name the key.
  const std::string m = OnlyProblem(NominalText(), {"torso.inertia_kg_m2.xz=-0.159"});
  EXPECT_NE(m.find("torso.inertia_kg_m2"), std::string::npos) << m;
  EXPECT_NE(m.find("centre of mass"), std::string::npos) << m;
}

TEST(PlantConfig, InertiaViolatingTriangleInequality) {
  // Shank about its COM: yy = zz = 0.0116 - 0.63 * 0.0964^2 = 5.74e-3, xx = 2.38e-4. Raising
  // zz to 0.0125 gives zz_com = 6.64e-3 > xx + yy = 5.98e-3: positive definite, not physical.
  const std::string m = OnlyProblem(NominalText(), {"legs.shank.inertia_kg_m2.zz=0.0125"});
  EXPECT_NE(m.find("legs.shank.inertia_kg_m2"), std::string::npos) << m;
  EXPECT_NE(m.find("triangle inequality"), std::string::npos) << m;
}

TEST(PlantConfig, ThighInertiaProblemNamesTheConfigKey) {
  // Thigh about its COM: zz_com = 0.0127 - 0.81 * 0.0784^2 = 7.72e-3, xx + yy = 8.09e-3;
  // zz = 0.014 gives zz_com = 9.02e-3: triangle inequality violated. The message must name the
  // key the user has to fix, legs.thigh_inertia_kg_m2.
  const auto problems = Problems(NominalText(), {"legs.thigh_inertia_kg_m2.zz=0.014"});
  ASSERT_FALSE(problems.empty());
  for (const auto& m : problems) {
    EXPECT_NE(m.find("legs.thigh_inertia_kg_m2"), std::string::npos) << m;
  }
}

TEST(PlantConfig, AllProblemsReportedAtOnce) {
  std::string text = Replace(NominalText(), "  kinetic_friction: 0.3", "  friction_model: 2");
  const std::vector<std::string> overrides = {"motor.inertia_kg_m2=heavy",
                                              "usea.spring_stiffness_nm_rad=-5",
                                              "gravity_m_s2=.nan", "ground.mu=1", "nonsense"};
  try {
    ParsePlantParameters(text, "test.yaml", overrides);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    const std::vector<std::string> expected = {"ground.friction_model",
                                               "ground.kinetic_friction",
                                               "motor.inertia_kg_m2",
                                               "usea.spring_stiffness_nm_rad",
                                               "gravity_m_s2",
                                               "ground.mu",
                                               "nonsense"};
    EXPECT_EQ(e.problems().size(), expected.size());
    const std::string what = e.what();
    for (const auto& key : expected) {
      EXPECT_NE(what.find(key), std::string::npos) << key << " not in:\n" << what;
    }
    // One problem per line of what().
    EXPECT_EQ(static_cast<std::size_t>(std::count(what.begin(), what.end(), '\n')),
              e.problems().size());
  }
}

TEST(PlantConfig, InconsistenciesAreReportedWithTheOtherProblems) {
  // Each value here is valid on its own, so the cross-checks can run: a user who misspells a
  // key and orders the friction coefficients wrongly should learn both at once.
  const std::string text = Replace(NominalText(), "  kinetic_friction: 0.3",
                                   "  kinetic_friction: 0.5\n  friction_model: 2");
  const auto problems = Problems(text);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_NE(all.find("ground.friction_model"), std::string::npos) << all;
  EXPECT_NE(all.find("must not exceed ground.static_friction"), std::string::npos) << all;
}

TEST(PlantConfig, ModelLoaderRejectsBadOverrides) {
  EXPECT_THROW(LoadPlantModel(DefaultPlantConfigPath(), {"ground.mu=1"}), ConfigError);
}

}  // namespace
}  // namespace kurmet::plant
