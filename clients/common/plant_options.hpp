// The plant options shared by kurmet-sim (every command) and kurmetctl (with --local): one
// definition of --plant and --plant-set, their help and their defaults.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "plant/plant_model.hpp"

namespace kurmet::clients {

struct PlantOptions {
  std::string plant_path;  // empty: the nominal configs/plant/kurmet.yaml
  std::vector<std::string> plant_set;
  /// Adds --plant and --plant-set; help_prefix ("With --local: ") leads their help.
  void Add(CLI::App& app, const std::string& help_prefix = {});
  /// Loads and validates; throws plant::ConfigError.
  std::shared_ptr<const plant::PlantModel> Load() const;
};

/// Exit codes of both programs: 0 success, 1 runtime error, 2 bad usage / input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

}  // namespace kurmet::clients
