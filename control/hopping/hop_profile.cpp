#include "control/hopping/hop_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "control/sequence_kind.hpp"
#include "plant/plant_config.hpp"
#include "plant/yaml_fields.hpp"

namespace kurmet::control {

int HopProfile::total_hops() const {
  int n = 0;
  for (const HopSegment& s : segments) n += s.hops;
  return n;
}

const HopSegment& HopProfile::SegmentOfHop(int index) const {
  int end = 0;
  for (const HopSegment& s : segments) {
    end += s.hops;
    if (index <= end) return s;
  }
  return segments.back();
}

std::vector<std::string> CheckHopProfile(const HopProfile& profile, const ProfileRange& range) {
  std::vector<std::string> problems;
  if (profile.segments.empty()) problems.push_back("segments: at least one segment is needed");
  for (std::size_t i = 0; i < profile.segments.size(); ++i) {
    const HopSegment& s = profile.segments[i];
    const std::string at = "segments[" + std::to_string(i) + "].";
    if (s.hops < 1 || s.hops > range.max_hops) {
      problems.push_back(at + "hops: " + std::to_string(s.hops) +
                         " is outside the allowed range [1, " + std::to_string(range.max_hops) +
                         "]");
    }
    CheckRange(problems, at + "height_m", s.height_m, range.min_height_m, range.max_height_m,
               "m (the rulebase's h_o range)");
    CheckRange(problems, at + "velocity_m_s", s.velocity_m_s, range.min_velocity_m_s,
               range.max_velocity_m_s, "m/s (the rulebase's v_o range)");
  }
  return problems;
}

namespace {

/// A mapping's key as written; a key that is itself a list or a mapping is no name.
std::string KeyName(const YAML::Node& key) {
  return key.IsScalar() ? key.Scalar() : std::string("(a key that is not a name)");
}

}  // namespace

HopProfile ParseHopProfile(const std::string& yaml_text, const std::string& source_name,
                           const ProfileRange& range) {
  const YAML::Node root = plant::ParseConfigYaml(yaml_text, source_name, "hop profile");
  std::vector<std::string> problems;
  HopProfile profile;
  if (!root.IsMap() || !root["segments"] || !root["segments"].IsSequence()) {
    problems.push_back("segments: expected a list of {hops, height_m, velocity_m_s}");
  } else {
    for (const auto& kv : root) {
      const std::string key = KeyName(kv.first);
      if (key != "segments") problems.push_back(key + ": unknown key");
    }
    const YAML::Node segments = root["segments"];
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const YAML::Node s = segments[i];
      const std::string at = "segments[" + std::to_string(i) + "].";
      HopSegment segment;
      if (!s.IsMap()) {
        problems.push_back("segments[" + std::to_string(i) +
                           "]: expected {hops, height_m, velocity_m_s}");
        continue;
      }
      for (const auto& kv : s) {
        const std::string key = KeyName(kv.first);
        if (key != "hops" && key != "height_m" && key != "velocity_m_s") {
          problems.push_back(at + key + ": unknown key (hops, height_m, velocity_m_s)");
        }
      }
      if (!s["hops"] || !YAML::convert<int>::decode(s["hops"], segment.hops)) {
        problems.push_back(at + "hops: expected a whole number of hops >= 1");
        segment.hops = 1;
      }
      const auto number = [&](const char* key, double* out) {
        if (!s[key] || !s[key].IsScalar() || !YAML::convert<double>::decode(s[key], *out)) {
          problems.push_back(at + key + ": expected a number");
          *out = std::nan("");
        }
      };
      number("height_m", &segment.height_m);
      number("velocity_m_s", &segment.velocity_m_s);
      profile.segments.push_back(segment);
    }
    const auto more = CheckHopProfile(profile, range);
    for (const std::string& p : more) {
      // A field already reported as unreadable is not reported again as out of range.
      bool duplicate = false;
      for (const std::string& q : problems) {
        duplicate = duplicate || p.substr(0, p.find(':')) == q.substr(0, q.find(':'));
      }
      if (!duplicate) problems.push_back(p);
    }
  }
  if (!problems.empty()) {
    for (auto& p : problems) p = source_name + ": " + p;
    throw plant::ConfigError(std::move(problems), "hop profile");
  }
  return profile;
}

HopProfile LoadHopProfile(const std::filesystem::path& path, const ProfileRange& range) {
  return ParseHopProfile(plant::ReadConfigText(path, "hop profile"), path.string(), range);
}

}  // namespace kurmet::control
