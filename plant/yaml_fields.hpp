// Reading a configuration document of named, range-checked numbers (configs/*.yaml): the
// YAML is flattened to dotted keys, a parameter visitor names every key once with its
// allowed range, and every problem (missing, unknown, wrong type, out of range, a bad
// override) is collected, so one run of a loader reports all of them. The plant and the
// controllers' configurations are read this way.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "plant/parameter_range.hpp"

namespace kurmet::plant {

/// "[min, max]".
std::string RangeText(const Range& r);

/// The YAML document of a configuration's text; if it is not YAML, a ConfigError naming
/// source_name (what: the kind of document, as ConfigError's).
YAML::Node ParseConfigYaml(const std::string& yaml_text, const std::string& source_name,
                           const std::string& what);
/// A configuration file's whole text; a ConfigError naming the path if it cannot be read.
std::string ReadConfigText(const std::filesystem::path& path, const std::string& what);

/// Flattens nested YAML maps into dotted keys; sequences and scalars are leaves.
void FlattenYaml(const YAML::Node& node, const std::string& prefix,
                 std::map<std::string, YAML::Node>& out, std::vector<std::string>& problems);

/// Reads each visited parameter from the flat key map and records what it used.
class YamlFieldReader {
 public:
  YamlFieldReader(const std::map<std::string, YAML::Node>& values,
                  std::vector<std::string>& problems)
      : values_(values), problems_(problems) {}

  void Scalar(const std::string& key, double& out, Range range, const char* doc);
  void Integer(const std::string& key, int& out, Range range, const char* doc);
  void Vector(const std::string& key, Vec3Param& out, Range range, const char* doc);
  void Flag(const std::string& key, bool& out, const char* doc);
  /// A sequence of min_size..max_size numbers, each in range.
  void List(const std::string& key, std::vector<double>& out, int min_size, int max_size,
            Range range, const char* doc);

  const std::set<std::string>& used() const { return used_; }
  /// Keys that are missing or could not be read as valid values.
  const std::set<std::string>& bad() const { return bad_; }

 private:
  /// The key's node; if missing, a problem naming the key and what it expects.
  const YAML::Node* Find(const std::string& key, const std::string& expected);
  void CheckRange(const std::string& key, double v, Range range);

  const std::map<std::string, YAML::Node>& values_;
  std::vector<std::string>& problems_;
  std::set<std::string> used_;
  std::set<std::string> bad_;
};

/// Collects the set of known keys without reading anything.
struct YamlKeyLister {
  std::set<std::string> keys;
  void Scalar(const std::string& k, double&, Range, const char*) { keys.insert(k); }
  void Integer(const std::string& k, int&, Range, const char*) { keys.insert(k); }
  void Vector(const std::string& k, Vec3Param&, Range, const char*) { keys.insert(k); }
  void Flag(const std::string& k, bool&, const char*) { keys.insert(k); }
  void List(const std::string& k, std::vector<double>&, int, int, Range, const char*) {
    keys.insert(k);
  }
};

/// Flattens the document root into the flat key map, applies the overrides ("dotted.key=value",
/// value in YAML syntax; override_option names the command-line option in messages) and reads every
/// parameter visit(visitor) names, appending every problem to *problems (unknown keys too).
/// Returns the reader's bad keys (missing or invalid), for cross-checks to skip.
template <class Params, class Visit>
std::set<std::string> ReadFlatYaml(const YAML::Node& root,
                                   const std::vector<std::string>& overrides,
                                   const char* override_option, Params& params, Visit visit,
                                   std::vector<std::string>* problems) {
  std::map<std::string, YAML::Node> flat;
  FlattenYaml(root, "", flat, *problems);
  YamlKeyLister lister;
  visit(params, lister);
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      problems->push_back(std::string(override_option) + " " + o + ": expected dotted.key=value");
      continue;
    }
    const std::string key = o.substr(0, eq);
    if (!lister.keys.contains(key)) {
      problems->push_back(std::string(override_option) + " " + key + ": unknown key");
      continue;
    }
    try {
      flat[key] = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      problems->push_back(std::string(override_option) + " " + key +
                          ": value is not valid YAML: " + e.what());
    }
  }
  YamlFieldReader reader(flat, *problems);
  visit(params, reader);
  for (const auto& kv : flat) {
    if (!reader.used().contains(kv.first)) problems->push_back(kv.first + ": unknown key");
  }
  return reader.bad();
}

}  // namespace kurmet::plant
