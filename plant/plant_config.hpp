// Loading configs/plant/*.yaml into PlantParameters, with every problem reported at once.
#pragma once

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

/// Thrown when a plant configuration cannot be used. what() lists every problem, one per
/// line, each naming the key and, where it applies, the allowed range.
class ConfigError : public std::runtime_error {
 public:
  /// what: the kind of document, "plant configuration" unless said ("hop profile", ...).
  explicit ConfigError(std::vector<std::string> problems,
                       const std::string& what = "plant configuration");
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// Parses YAML text (source_name is used in messages), applies overrides of the form
/// "dotted.key=value" (value in YAML syntax, e.g. "legs.shank.com_m=[0.1,0,0]"), and
/// validates: unknown keys, missing keys, wrong types, out-of-range values and physically
/// inconsistent combinations are all errors.
PlantParameters ParsePlantParameters(const std::string& yaml_text, const std::string& source_name,
                                     const std::vector<std::string>& overrides = {});

/// Reads the file at path and calls ParsePlantParameters.
PlantParameters LoadPlantParameters(const std::string& path,
                                    const std::vector<std::string>& overrides = {});

/// The nominal plant configuration, relative to the configs directory.
inline constexpr char kPlantConfigFile[] = "plant/kurmet.yaml";

/// The path of the nominal configuration: kPlantConfigFile in the configs directory chosen by
/// config_dir_flag (--config-dir), $KURMET_CONFIG_DIR or the program's location
/// (plant/config_location.hpp). Throws ConfigNotFoundError if it does not exist.
std::string DefaultPlantConfigPath(const std::filesystem::path& config_dir_flag = {});

/// Cross-parameter checks (friction ordering, current limits, valid inertia tensors, ...).
/// Returns one message per problem; empty when the parameters are consistent.
std::vector<std::string> CheckPlantParameters(const PlantParameters& parameters);

/// The same, skipping every check that involves a key for which usable(keys) is false
/// (used by the loader for keys that are missing or invalid).
std::vector<std::string> CheckPlantParameters(
    const PlantParameters& parameters,
    const std::function<bool(std::initializer_list<const char*>)>& usable);

}  // namespace kurmet::plant
