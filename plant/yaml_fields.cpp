#include "plant/yaml_fields.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "plant/plant_config.hpp"

namespace kurmet::plant {

std::string RangeText(const Range& r) {
  // Up to 10 significant digits: a bound such as 1023.875 or 2147483647 shows as it is (the
  // stream's 6 would print 1023.88, a value the range rejects), and 0.001 or 1.2 stay short.
  char text[64];
  std::snprintf(text, sizeof text, "[%.10g, %.10g]", r.min, r.max);
  return text;
}

YAML::Node ParseConfigYaml(const std::string& yaml_text, const std::string& source_name,
                           const std::string& what) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError({source_name + ": not valid YAML: " + e.what()}, what);
  }
}

std::string ReadConfigText(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path.string() + ": cannot be read"}, what);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Flattens nested YAML maps into dotted keys; sequences and scalars are leaves.
void FlattenYaml(const YAML::Node& node, const std::string& prefix,
                 std::map<std::string, YAML::Node>& out, std::vector<std::string>& problems) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      FlattenYaml(kv.second, prefix.empty() ? key : prefix + "." + key, out, problems);
    }
    return;
  }
  if (prefix.empty()) {
    problems.push_back("the document must be a YAML mapping of parameter groups");
    return;
  }
  out[prefix] = node;
}

void YamlFieldReader::Scalar(const std::string& key, double& out, Range range, const char*) {
  const YAML::Node* node = Find(key, "a number, allowed range " + RangeText(range));
  if (node == nullptr) return;
  double v = 0;
  if (!node->IsScalar() || !YAML::convert<double>::decode(*node, v)) {
    problems_.push_back(key + ": expected a number, allowed range " + RangeText(range));
    bad_.insert(key);
    return;
  }
  CheckRange(key, v, range);
  out = v;
}

void YamlFieldReader::Integer(const std::string& key, int& out, Range range, const char*) {
  const YAML::Node* node = Find(key, "an integer, allowed range " + RangeText(range));
  if (node == nullptr) return;
  int v = 0;
  if (!node->IsScalar() || !YAML::convert<int>::decode(*node, v)) {
    problems_.push_back(key + ": expected an integer, allowed range " + RangeText(range));
    bad_.insert(key);
    return;
  }
  CheckRange(key, v, range);
  out = v;
}

void YamlFieldReader::Vector(const std::string& key, Vec3Param& out, Range range, const char*) {
  const YAML::Node* node =
      Find(key, "a sequence of 3 numbers [x, y, z], each in " + RangeText(range));
  if (node == nullptr) return;
  if (!node->IsSequence() || node->size() != 3) {
    problems_.push_back(key + ": expected a sequence of 3 numbers [x, y, z], each in " +
                        RangeText(range));
    bad_.insert(key);
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    double v = 0;
    if (!(*node)[i].IsScalar() || !YAML::convert<double>::decode((*node)[i], v)) {
      problems_.push_back(key + "[" + std::to_string(i) + "]: expected a number in " +
                          RangeText(range));
      bad_.insert(key);
      return;
    }
    CheckRange(key + "[" + std::to_string(i) + "]", v, range);
    out[i] = v;
  }
}

void YamlFieldReader::Flag(const std::string& key, bool& out, const char*) {
  const YAML::Node* node = Find(key, "true or false");
  if (node == nullptr) return;
  bool v = false;
  if (!node->IsScalar() || !YAML::convert<bool>::decode(*node, v)) {
    problems_.push_back(key + ": expected true or false");
    bad_.insert(key);
    return;
  }
  out = v;
}

void YamlFieldReader::List(const std::string& key, std::vector<double>& out, int min_size,
                           int max_size, Range range, const char*) {
  const YAML::Node* node =
      Find(key, "a sequence of " + std::to_string(min_size) + " to " + std::to_string(max_size) +
                    " numbers, each in " + RangeText(range));
  if (node == nullptr) return;
  const int n = node->IsSequence() ? static_cast<int>(node->size()) : -1;
  if (n < min_size || n > max_size) {
    problems_.push_back(key + ": expected a sequence of " + std::to_string(min_size) + " to " +
                        std::to_string(max_size) + " numbers, each in " + RangeText(range));
    bad_.insert(key);
    return;
  }
  std::vector<double> values(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!(*node)[i].IsScalar() || !YAML::convert<double>::decode((*node)[i], values[i])) {
      problems_.push_back(item + ": expected a number in " + RangeText(range));
      bad_.insert(key);
      return;
    }
    CheckRange(item, values[i], range);
  }
  out = std::move(values);
}

const YAML::Node* YamlFieldReader::Find(const std::string& key, const std::string& expected) {
  used_.insert(key);
  const auto it = values_.find(key);
  if (it == values_.end()) {
    problems_.push_back(key + ": missing (expected " + expected + ")");
    bad_.insert(key);
    return nullptr;
  }
  return &it->second;
}

void YamlFieldReader::CheckRange(const std::string& key, double v, Range range) {
  if (!std::isfinite(v) || v < range.min || v > range.max) {
    bad_.insert(key.substr(0, key.find('[')));
    std::ostringstream s;
    s << key << ": " << v << " is outside the allowed range " << RangeText(range);
    problems_.push_back(s.str());
  }
}

}  // namespace kurmet::plant
