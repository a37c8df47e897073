#include "plant/plant_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

#include "plant/config_location.hpp"
#include "plant/rigid_body_inertia.hpp"
#include "plant/yaml_fields.hpp"

namespace kurmet::plant {
namespace {

std::string JoinLines(const std::string& what, const std::vector<std::string>& lines) {
  std::string out = "invalid " + what + ":";
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

/// inertia_key and com_key are the config keys the tensor and the centre of mass come from.
void CheckLink(const std::string& inertia_key, const std::string& com_key, double mass,
               const Vec3Param& com, const InertiaParam& inertia,
               std::vector<std::string>& problems) {
  const Eigen::Matrix3d about_com =
      InertiaAboutCom(InertiaTensorAboutOrigin(inertia), mass, ToVector(com));
  if (auto why = PhysicalInertiaProblem(about_com)) {
    problems.push_back(inertia_key + ": with " + com_key + ", the " + *why +
                       " (products of inertia are P_xy = integral of x*y dm, as in Table A.3)");
  }
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems, const std::string& what)
    : std::runtime_error(JoinLines(what, problems)), problems_(std::move(problems)) {}

std::vector<std::string> CheckPlantParameters(const PlantParameters& p) {
  return CheckPlantParameters(p, [](std::initializer_list<const char*>) { return true; });
}

std::vector<std::string> CheckPlantParameters(
    const PlantParameters& p,
    const std::function<bool(std::initializer_list<const char*>)>& usable) {
  std::vector<std::string> problems;
  if (usable({"ground.kinetic_friction", "ground.static_friction"}) &&
      p.ground.kinetic_friction > p.ground.static_friction) {
    problems.push_back("ground.kinetic_friction: must not exceed ground.static_friction (" +
                       std::to_string(p.ground.static_friction) + ")");
  }
  if (usable({"amplifier.continuous_current_a", "amplifier.peak_current_a"}) &&
      p.amplifier.continuous_current_a > p.amplifier.peak_current_a) {
    problems.push_back(
        "amplifier.continuous_current_a: must not exceed amplifier.peak_current_a (" +
        std::to_string(p.amplifier.peak_current_a) + ")");
  }
  if (usable({"joint_limits.knee_min_rad", "joint_limits.knee_max_rad"}) &&
      p.joint_limits.knee_min_rad >= p.joint_limits.knee_max_rad) {
    problems.push_back("joint_limits.knee_min_rad: must be below joint_limits.knee_max_rad");
  }
  if (usable({"sensors.adc_min_v", "sensors.adc_max_v"}) &&
      p.sensors.adc_min_v >= p.sensors.adc_max_v) {
    problems.push_back("sensors.adc_min_v: must be below sensors.adc_max_v");
  }
  if (usable({"foot.radius_m", "legs.shank_length_m"}) &&
      p.foot.radius_m >= p.legs.shank_length_m) {
    problems.push_back("foot.radius_m: must be smaller than legs.shank_length_m (" +
                       std::to_string(p.legs.shank_length_m) + ")");
  }
  if (usable({"foot.contact_points", "foot.arc_half_angle_rad"}) && p.foot.contact_points > 1 &&
      p.foot.arc_half_angle_rad <= 0.0) {
    problems.push_back("foot.arc_half_angle_rad: must be positive when foot.contact_points > 1");
  }
  const double ratio = p.integration.control_period_s / p.position_loop.servo_period_s;
  if (usable({"integration.control_period_s", "position_loop.servo_period_s"}) &&
      (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 0.5)) {
    problems.push_back(
        "integration.control_period_s: must be a whole multiple of position_loop.servo_period_s");
  }
  // An inertia check needs the link's mass, centre of mass and all six inertia entries.
  auto link_usable = [&](const std::string& mass, const std::string& com,
                         const std::string& inertia) {
    for (const char* e : {".xx", ".yy", ".zz", ".xy", ".xz", ".yz"}) {
      if (!usable({(inertia + e).c_str()})) return false;
    }
    return usable({mass.c_str(), com.c_str()});
  };
  struct Link {
    const char *inertia, *mass, *com;
    double mass_kg;
    const Vec3Param& com_m;
    const InertiaParam& inertia_kg_m2;
  };
  const Link links[] = {
      {"boom.boom2.inertia_kg_m2", "boom.boom2.mass_kg", "boom.boom2.com_m", p.boom.boom2.mass_kg,
       p.boom.boom2.com_m, p.boom.boom2.inertia_kg_m2},
      {"torso.inertia_kg_m2", "torso.mass_kg", "torso.com_m", p.torso.link.mass_kg,
       p.torso.link.com_m, p.torso.link.inertia_kg_m2},
      {"legs.thigh_inertia_kg_m2", "legs.thigh_mass_kg", "legs.right_thigh_com_m",
       p.legs.thigh_mass_kg, p.legs.right_thigh_com_m, p.legs.thigh_inertia_kg_m2},
      {"legs.thigh_inertia_kg_m2", "legs.thigh_mass_kg", "legs.left_thigh_com_m",
       p.legs.thigh_mass_kg, p.legs.left_thigh_com_m, p.legs.thigh_inertia_kg_m2},
      {"legs.shank.inertia_kg_m2", "legs.shank.mass_kg", "legs.shank.com_m", p.legs.shank.mass_kg,
       p.legs.shank.com_m, p.legs.shank.inertia_kg_m2},
  };
  for (const Link& l : links) {
    if (link_usable(l.mass, l.com, l.inertia)) {
      CheckLink(l.inertia, l.com, l.mass_kg, l.com_m, l.inertia_kg_m2, problems);
    }
  }
  return problems;
}

PlantParameters ParsePlantParameters(const std::string& yaml_text, const std::string& source_name,
                                     const std::vector<std::string>& overrides) {
  const YAML::Node root = ParseConfigYaml(yaml_text, source_name, "plant configuration");
  std::vector<std::string> problems;
  PlantParameters params;
  const std::set<std::string> bad = ReadFlatYaml(
      root, overrides, "--plant-set", params,
      [](PlantParameters& p, auto& visitor) { VisitParameters(p, visitor); }, &problems);
  // Cross-checks run on every combination whose keys were all read validly, so they are
  // reported together with the other problems.
  auto consistency = CheckPlantParameters(params, [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys) {
      if (bad.contains(k)) return false;
    }
    return true;
  });
  problems.insert(problems.end(), consistency.begin(), consistency.end());
  if (!problems.empty()) {
    for (auto& p : problems) p = source_name + ": " + p;
    throw ConfigError(std::move(problems));
  }
  return params;
}

PlantParameters LoadPlantParameters(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path + ": cannot open the plant configuration"});
  std::stringstream text;
  text << in.rdbuf();
  return ParsePlantParameters(text.str(), path, overrides);
}

std::string DefaultPlantConfigPath(const std::filesystem::path& config_dir_flag) {
  return FindConfigFile(kPlantConfigFile, config_dir_flag).string();
}

}  // namespace kurmet::plant
