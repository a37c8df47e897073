#include "plant/plant_yaml_edit.hpp"

#include <charconv>
#include <map>
#include <sstream>
#include <stdexcept>

#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

struct Entry {
  std::size_t indent;
  std::string key;
};

// Where a line's value ends: at a '#' that starts a comment (after a space), else the end.
std::size_t CommentStart(const std::string& line, std::size_t from) {
  for (std::size_t i = from; i < line.size(); ++i) {
    if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) return i;
  }
  return std::string::npos;
}

}  // namespace

std::string YamlNumber(double v) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  std::string s(text, end);
  // YAML reads "2" as an integer; the plant's scalars are real numbers either way, but a
  // point keeps the file's style.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string EditYamlValues(const std::string& text, const std::string& source_name,
                           const std::vector<std::pair<std::string, std::string>>& edits) {
  std::map<std::string, std::string> pending;
  for (const auto& [key, value] : edits) pending[key] = value;  // the last one wins, as loading
  std::istringstream in(text);
  std::ostringstream out;
  std::vector<Entry> parents;
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t indent = line.find_first_not_of(' ');
    const std::size_t colon = line.find(':', indent == std::string::npos ? 0 : indent);
    const bool entry = indent != std::string::npos && line[indent] != '#' && line[indent] != '-' &&
                       colon != std::string::npos;
    if (!entry) {
      out << line << '\n';
      continue;
    }
    while (!parents.empty() && parents.back().indent >= indent) parents.pop_back();
    const std::string key = line.substr(indent, colon - indent);
    std::string dotted;
    for (const Entry& p : parents) dotted += p.key + ".";
    dotted += key;
    const std::size_t comment = CommentStart(line, colon + 1);
    const std::string value = line.substr(
        colon + 1, comment == std::string::npos ? std::string::npos : comment - colon - 1);
    if (value.find_first_not_of(" \t\r") == std::string::npos) {
      parents.push_back({indent, key});  // a mapping's key: its entries follow, indented
      out << line << '\n';
      continue;
    }
    const auto found = pending.find(dotted);
    if (found == pending.end()) {
      out << line << '\n';
      continue;
    }
    std::string edited = line.substr(0, colon + 1) + " " + found->second;
    if (comment != std::string::npos) {
      // The comment stays in its column when the new value leaves room.
      edited += std::string(edited.size() + 1 < comment ? comment - edited.size() : 1, ' ');
      edited += line.substr(comment);
    }
    out << edited << '\n';
    pending.erase(found);
  }
  if (!pending.empty()) {
    throw std::invalid_argument(source_name + ": no entry '" + pending.begin()->first +
                                "' to set (the text must hold it as 'key: value' in a block "
                                "mapping)");
  }
  return out.str();
}

std::string EditPlantYaml(const std::string& text, const std::string& source_name,
                          const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string result = EditYamlValues(text, source_name, edits);
  ParsePlantParameters(result, source_name);  // throws ConfigError if it does not load
  return result;
}

}  // namespace kurmet::plant
