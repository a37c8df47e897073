// A hop profile (Tables 4.1, 4.3): segments of hops at a desired height and velocity.
// YAML: segments: [{hops: 5, height_m: 0.58, velocity_m_s: 0.0}, ...]. Validated against the
// range a rulebase covers; every problem names the segment, the field and the allowed range.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace kurmet::control {

struct HopSegment {
  int hops = 1;
  double height_m = 0.58;
  double velocity_m_s = 0;
};

struct HopProfile {
  std::vector<HopSegment> segments;
  int total_hops() const;
  /// The segment of hop index (1-based); the last segment's beyond the end.
  const HopSegment& SegmentOfHop(int index) const;
};

/// The heights and velocities a profile may ask for: the span of a rulebase's h_o and v_o
/// centres.
struct ProfileRange {
  double min_height_m = 0.54, max_height_m = 0.62;
  double min_velocity_m_s = -0.6, max_velocity_m_s = 0.6;
  int max_hops = 10000;
};

/// Problems with the segments, each "segments[i].field: ... allowed range [lo, hi] unit".
std::vector<std::string> CheckHopProfile(const HopProfile& profile, const ProfileRange& range);

/// Parses the YAML text (unknown keys, missing fields and non-numbers are errors too) and
/// checks it; throws plant::ConfigError listing every problem, each prefixed by source_name.
HopProfile ParseHopProfile(const std::string& yaml_text, const std::string& source_name,
                           const ProfileRange& range);
HopProfile LoadHopProfile(const std::filesystem::path& path, const ProfileRange& range);

}  // namespace kurmet::control
