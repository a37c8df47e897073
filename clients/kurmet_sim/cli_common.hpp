// Options shared by the kurmet-sim commands: the plant configuration and the integrator.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::sim_cli {

struct PlantOptions {
  std::string config_dir;  // empty: $KURMET_CONFIG_DIR, else beside the program
  std::string plant_path;  // empty: plant/kurmet.yaml in the configs directory
  std::vector<std::string> plant_set;
  void Add(CLI::App& app);
  /// Loads and validates; throws plant::ConfigError or plant::ConfigNotFoundError.
  std::shared_ptr<const plant::PlantModel> Load() const;
};

/// Exit codes shared with kurmetctl: 0 success, 1 runtime error, 2 bad usage / input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

}  // namespace kurmet::sim_cli
