// Where kurmet's configuration files are found: one configs directory, chosen by
// --config-dir, else $KURMET_CONFIG_DIR, else the directory installed beside the program.
//
// The build copies configs/ into build/share/kurmet/configs and `cmake --install` puts it in
// PREFIX/share/kurmet/configs, beside build/bin and PREFIX/bin, so a program finds its
// configs the same way in the build tree and installed, with no path compiled in.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace kurmet::plant {

/// The environment variable naming the configs directory.
inline constexpr char kConfigDirEnvVar[] = "KURMET_CONFIG_DIR";
/// The configs directory relative to the directory of the running executable.
inline constexpr char kConfigDirFromExecutable[] = "../share/kurmet/configs";
/// How every program's --config-dir option describes its default.
inline constexpr char kConfigDirDefaultHelp[] =
    "(default: $KURMET_CONFIG_DIR if set, else ../share/kurmet/configs from the program's "
    "directory)";

/// Thrown when the configs directory or a file in it does not exist. what() names the file
/// looked for, the path tried and each of the three places in the order they are consulted.
class ConfigNotFoundError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which of the three places gave the configs directory.
enum class ConfigDirSource { kFlag, kEnvironment, kExecutable };

struct ConfigDir {
  std::filesystem::path path;
  ConfigDirSource source;
};

/// The configs directory, whether or not it exists: config_dir_flag if not empty, else
/// $KURMET_CONFIG_DIR if set and not empty, else kConfigDirFromExecutable from the
/// directory of /proc/self/exe. The first place that names a directory is the one used:
/// a later place is not consulted when the file is missing from an earlier one. Throws
/// ConfigNotFoundError if none names a directory (the executable's path is unreadable).
ConfigDir FindConfigDir(const std::filesystem::path& config_dir_flag = {});

/// The path of the config file relative_path (e.g. "plant/kurmet.yaml") in the configs
/// directory of FindConfigDir(config_dir_flag). Throws ConfigNotFoundError if the directory
/// or the file does not exist.
std::filesystem::path FindConfigFile(const std::filesystem::path& relative_path,
                                     const std::filesystem::path& config_dir_flag = {});

}  // namespace kurmet::plant
