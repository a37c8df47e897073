// The rulebase file: versioned JSON (README "Rulebase files"), one rule per line.
//
//   {"format": "kurmet.rulebase", "version": 1,
//    "centres": {"h_o": [...], "v_o": [...], "dh_d": [...], "dv_d": [...]},
//    "rules": [{"index": "2422", "thrust_comm_motor_rad": 61.8, "thrust_diff_motor_rad": 7.4,
//               "training": {"iterations": 120, "converged": true, "height_error_m": 0.0004,
//                            "velocity_error_m_s": -0.003}}, ...],
//    "metadata": {...}}
//
// Every rule appears exactly once; "training" is optional (never trained), a training error
// may be null (not measured); "metadata" is an optional free-form object kept as is.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "control/fuzzy/rulebase.hpp"

namespace kurmet::control::fuzzy {

inline constexpr const char* kRulebaseFormat = "kurmet.rulebase";

/// Throws std::runtime_error naming source_name and, for each problem, the rule index or
/// the JSON pointer: not JSON, wrong format or version, unknown keys, bad centres, a rule
/// index malformed, off the grid, duplicated or missing, non-finite outputs.
Rulebase ParseRulebaseJson(std::string_view text, const std::string& source_name);

/// Stable, human-readable, and exact: ParseRulebaseJson reads back every double bit for bit.
/// Throws std::invalid_argument if an output or training error is infinite, an output is
/// NaN, or the metadata is not a JSON object (such a file could not be read back).
std::string RulebaseToJson(const Rulebase& rulebase);

/// ParseRulebaseJson of the file's contents, errors naming the file.
Rulebase ReadRulebaseFile(const std::filesystem::path& path);
/// Atomic: a temporary file beside it, fsync, rename (control/fuzzy/atomic_file.hpp).
void WriteRulebaseFile(const std::filesystem::path& path, const Rulebase& rulebase);

}  // namespace kurmet::control::fuzzy
