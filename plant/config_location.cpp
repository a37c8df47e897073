#include "plant/config_location.hpp"

#include <cstdlib>
#include <optional>
#include <system_error>

namespace kurmet::plant {
namespace {

namespace fs = std::filesystem;

std::optional<fs::path> FromEnvironment() {
  const char* value = std::getenv(kConfigDirEnvVar);
  if (value == nullptr || *value == '\0') return std::nullopt;
  return fs::path(value);
}

/// kConfigDirFromExecutable resolved against the directory of /proc/self/exe (symlinks to
/// the executable resolved, so a link in another bin/ still finds the installed configs).
std::optional<fs::path> FromExecutable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::nullopt;
  return (exe.parent_path() / kConfigDirFromExecutable).lexically_normal();
}

/// One line per place, in lookup order, saying what it names and whether it was used.
std::string Places(const fs::path& config_dir_flag, const std::optional<ConfigDirSource> used) {
  const auto env = FromEnvironment();
  const auto exe = FromExecutable();
  const auto line = [&](int n, const std::string& place, const std::optional<fs::path>& dir,
                        const char* unset, ConfigDirSource source) {
    std::string text = "\n  " + std::to_string(n) + ". " + place + ": ";
    text += dir ? dir->string() : unset;
    if (dir) {
      if (used == source) {
        text += " (used)";
      } else if (used) {
        text += " (not consulted)";
      }
    }
    return text;
  };
  std::optional<fs::path> flag;
  if (!config_dir_flag.empty()) flag = config_dir_flag;
  return "\nthe configs directory is the first of:" +
         line(1, "--config-dir", flag, "not given", ConfigDirSource::kFlag) +
         line(2, std::string("$") + kConfigDirEnvVar, env, "not set",
              ConfigDirSource::kEnvironment) +
         line(3, std::string(kConfigDirFromExecutable) + " from the program's directory", exe,
              "unknown (/proc/self/exe cannot be read)", ConfigDirSource::kExecutable);
}

}  // namespace

ConfigDir FindConfigDir(const fs::path& config_dir_flag) {
  if (!config_dir_flag.empty()) return {config_dir_flag, ConfigDirSource::kFlag};
  if (auto env = FromEnvironment()) return {*env, ConfigDirSource::kEnvironment};
  if (auto exe = FromExecutable()) return {*exe, ConfigDirSource::kExecutable};
  throw ConfigNotFoundError("no configs directory" + Places(config_dir_flag, std::nullopt));
}

fs::path FindConfigFile(const fs::path& relative_path, const fs::path& config_dir_flag) {
  const ConfigDir dir = FindConfigDir(config_dir_flag);
  const std::string what = "config file " + relative_path.string() + " not found: ";
  std::error_code ec;
  if (!fs::is_directory(dir.path, ec)) {
    const bool exists = fs::exists(dir.path, ec);
    throw ConfigNotFoundError(what + "the configs directory " + dir.path.string() +
                              (exists ? " is not a directory" : " does not exist") +
                              Places(config_dir_flag, dir.source));
  }
  const fs::path file = dir.path / relative_path;
  if (!fs::is_regular_file(file, ec)) {
    const bool exists = fs::exists(file, ec);
    throw ConfigNotFoundError(what + file.string() +
                              (exists ? " is not a regular file" : " does not exist") +
                              Places(config_dir_flag, dir.source));
  }
  return file;
}

}  // namespace kurmet::plant
