// Edits of a configuration's YAML text (a plant's, a hopping file's) that keep its layout and
// comments: each value replaced by key, as --plant-set names it ("usea.pretension_torque_nm"),
// with YAML text ("2.4", "[0.1, 0, 0]"). What a fit or a tuning writes back as a file a lab
// reads and diffs.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace kurmet::plant {

/// The text with every (dotted key, YAML value text) replaced (a key given twice: the later
/// value), any YAML file of block mappings (a plant's, a hopping configuration's). Throws
/// std::invalid_argument naming a key the text does not hold as a block mapping entry.
std::string EditYamlValues(const std::string& text, const std::string& source_name,
                           const std::vector<std::pair<std::string, std::string>>& edits);

/// The text with every (dotted key, YAML value text) replaced (a key given twice: the later
/// value, as --plant-set overrides apply), then parsed again as a plant
/// configuration (source_name in its messages) to check it loads. Throws
/// std::invalid_argument naming a key the text does not hold as a block mapping entry, and
/// ConfigError if the edited text does not load.
std::string EditPlantYaml(const std::string& text, const std::string& source_name,
                          const std::vector<std::pair<std::string, std::string>>& edits);

/// The shortest text that reads back as exactly v.
std::string YamlNumber(double v);

}  // namespace kurmet::plant
