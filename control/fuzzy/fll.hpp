// The rulebase in the FuzzyLite Language (FLL) of fuzzylite 6.0, so that an independent
// implementation can evaluate it (README "FLL"). The mapping:
//   - one InputVariable per input (h_o, v_o, dh_d, dv_d), one term per membership function
//     named mf1..mfN: Triangle(c[k-1], c[k], c[k+1]) inside, and Ramp(c[1], c[0]) /
//     Ramp(c[N-2], c[N-1]) at the ends, which saturate at 1 beyond the outer centres
//     exactly like the controller's outer functions (Fig. 3.10);
//   - OutputVariables thrust_comm_motor_rad and thrust_diff_motor_rad, WeightedAverage
//     (Takagi-Sugeno, Eq. 3.4), one Constant term per rule named after it (r2422), default
//     nan (only a NaN input fires no rule);
//   - one RuleBlock: conjunction AlgebraicProduct (Eq. 3.3), activation General, one rule
//     per rule index: "if h_o is mf2 and v_o is mf4 and dh_d is mf2 and dv_d is mf2 then
//     thrust_comm_motor_rad is r2422 and thrust_diff_motor_rad is r2422".
// Training records and metadata travel in comment lines that fuzzylite ignores:
//   # kurmet-training: 2422 iterations=120 converged=true height_error_m=0.0004
//   velocity_error_m_s=nan # kurmet-metadata: {"trained_with": ...}
// Numbers are written in the shortest form that reads back exactly.
#pragma once

#include <string>
#include <string_view>

#include "control/fuzzy/rulebase.hpp"

namespace kurmet::control::fuzzy {

/// Throws std::invalid_argument if engine_name is empty or holds '#' or a line break, if an
/// output is not finite, or if the metadata is not a JSON object.
std::string ExportFll(const Rulebase& rulebase, std::string_view engine_name = "kurmet");

/// The project's own reader of the FLL that ExportFll writes (and that fuzzylite's
/// FllExporter writes for such an engine): not a general FLL reader. Throws
/// std::runtime_error naming source_name and the line of each problem: syntax, unknown keys,
/// variables or terms, membership functions that do not form the triangle grid, rules that
/// are not one product of one term per input with one Constant per output, a rule index
/// missing or given twice.
Rulebase ImportFll(std::string_view text, const std::string& source_name);

}  // namespace kurmet::control::fuzzy
