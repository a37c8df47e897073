// `kurmetctl rulebase ...`: the fuzzy rulebase files of control/fuzzy inspected, converted
// to and from FLL, evaluated and plotted. No server is involved.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

namespace kurmet::ctl {

/// The rulebase command group and what its options fill in.
struct RulebaseCommands {
  CLI::App* group = nullptr;
  CLI::App* show = nullptr;
  CLI::App* export_fll = nullptr;
  CLI::App* import_fll = nullptr;
  CLI::App* eval = nullptr;
  CLI::App* curves = nullptr;
  std::string file;                    // the rulebase (JSON): show, export, eval, curves
  std::string rule;                    // show --rule INDEX
  std::string fll_path;                // export --fll OUT, import --fll IN
  std::string out_path;                // import --out
  std::string engine_name = "kurmet";  // export --name
  std::string at;                      // eval --at h_o,v_o,dh_d,dv_d
  std::string plot_path;               // curves --plot
  std::string data_path;               // curves --data
};

/// Adds `rulebase` and its commands to app; commands must outlive app's parsing.
void AddRulebaseCommands(CLI::App& app, RulebaseCommands& commands);

/// Runs the parsed command: output on out (JSON with json), errors on err naming the file
/// and the problem. Returns the exit code: 0, 1 (cannot write, gnuplot failed), 2 (a
/// missing or malformed input file or row, a bad option value).
int RunRulebase(const RulebaseCommands& commands, bool json, std::istream& in, std::ostream& out,
                std::ostream& err);

}  // namespace kurmet::ctl
