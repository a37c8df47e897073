// The plant options shared by kurmet-sim (every command) and kurmetctl (with --local): one
// definition of --config-dir, --plant and --plant-set, their help and their defaults.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "plant/plant_model.hpp"

namespace kurmet::clients {

struct PlantOptions {
  std::string config_dir;  // empty: $KURMET_CONFIG_DIR, else beside the program
  std::string plant_path;  // empty: plant/kurmet.yaml in the configs directory
  std::vector<std::string> plant_set;
  /// Adds --config-dir, --plant and --plant-set; help_prefix ("With --local: ") leads their
  /// help.
  void Add(CLI::App& app, const std::string& help_prefix = {});
  /// Loads and validates; throws plant::ConfigError or plant::ConfigNotFoundError.
  std::shared_ptr<const plant::PlantModel> Load() const;
};

/// Exit codes of both programs: 0 success, 1 runtime error, 2 bad usage / input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

}  // namespace kurmet::clients
