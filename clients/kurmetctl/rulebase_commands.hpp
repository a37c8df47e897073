// `kurmetctl rulebase ...`: the fuzzy rulebase files of control/fuzzy inspected, converted
// to and from FLL, evaluated and plotted. No server is involved.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

namespace kurmet::ctl {

/// The file commands of the `rulebase` group and what their options fill in.
struct RulebaseCommands {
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

/// Adds show, export, import, eval and curves to group, the `rulebase` command (made by the
/// caller, so that other rulebase commands can join it); commands must outlive the parsing.
void AddRulebaseCommands(CLI::App& group, RulebaseCommands& commands);

/// Whether one of these commands was given.
bool RulebaseCommandParsed(const RulebaseCommands& commands);

/// Runs the parsed command (RulebaseCommandParsed must hold): output on out (JSON with json),
/// errors on err naming the file and the problem. Returns the exit code: 0, 1 (cannot write,
/// gnuplot failed), 2 (a missing or malformed input file or row, a bad option value).
int RunRulebase(const RulebaseCommands& commands, bool json, std::istream& in, std::ostream& out,
                std::ostream& err);

}  // namespace kurmet::ctl
