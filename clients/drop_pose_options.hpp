// The drop test's pose options, shared by `kurmet-sim drop` and `kurmetctl drop`, so that
// both accept the same flags with the same defaults (those of plant::DropSettings).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "plant/drop_test.hpp"

namespace kurmet::clients {

inline void AddDropPoseOptions(CLI::App& command, plant::DropSettings& settings,
                               const std::string& duration_help) {
  command.add_option("--height", settings.torso_height_m, "Torso height at release (m)")
      ->capture_default_str();
  command.add_option("--thigh-deg", settings.thigh_deg, "Thigh link angle (deg)")
      ->capture_default_str();
  command.add_option("--shank-deg", settings.shank_deg, "Shank link angle (deg)")
      ->capture_default_str();
  command.add_option("--duration", settings.duration_s, duration_help)->capture_default_str();
}

}  // namespace kurmet::clients
