#include "clients/kurmetctl/rulebase_commands.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "clients/common/plant_options.hpp"
#include "clients/common/plot.hpp"
#include "clients/kurmetctl/rulebase_curves.hpp"
#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/fll.hpp"
#include "control/fuzzy/rulebase_file.hpp"

namespace kurmet::ctl {

namespace fuzzy = control::fuzzy;
using clients::kExitError;
using clients::kExitOk;
using clients::kExitUsage;

void AddRulebaseCommands(CLI::App& group, RulebaseCommands& c) {
  c.show = group.add_subcommand(
      "show", "Summary of a rulebase (centres, rules, training), or one rule with --rule");
  c.show->add_option("file", c.file, "Rulebase file (JSON)")->required();
  c.show->add_option("--rule", c.rule, "One rule by index, e.g. 2422");

  c.export_fll = group.add_subcommand(
      "export", "Write the rulebase in the FuzzyLite Language (fuzzylite 6.0)");
  c.export_fll->add_option("file", c.file, "Rulebase file (JSON)")->required();
  c.export_fll->add_option("--fll", c.fll_path, "FLL file to write")->required();
  c.export_fll->add_option("--name", c.engine_name, "Engine name in the FLL")
      ->capture_default_str();

  c.import_fll = group.add_subcommand(
      "import", "Read an FLL file (as `rulebase export` writes it) into a rulebase file");
  c.import_fll->add_option("--fll", c.fll_path, "FLL file to read")->required();
  c.import_fll->add_option("--out", c.out_path, "Rulebase file (JSON) to write")->required();

  c.eval = group.add_subcommand(
      "eval",
      "Controller outputs: reads rows 'h_o v_o dh_d dv_d' (SI) from stdin, prints "
      "'theta_thr_comm theta_thr_diff' (motor-side rad) per row");
  c.eval->add_option("file", c.file, "Rulebase file (JSON)")->required();
  c.eval->add_option("--at", c.at, "One state instead of stdin: h_o,v_o,dh_d,dv_d");

  c.curves = group.add_subcommand(
      "curves",
      "Plot the fuzzy curves of thesis Figs. 4.1-4.4 (outputs against v_o) with "
      "gnuplot");
  c.curves->add_option("file", c.file, "Rulebase file (JSON)")->required();
  c.curves->add_option("--plot", c.plot_path, "PNG file to write")->required();
  c.curves->add_option("--data", c.data_path, "Also write the curves as a text table here");
}

bool RulebaseCommandParsed(const RulebaseCommands& c) {
  return c.show->parsed() || c.export_fll->parsed() || c.import_fll->parsed() || c.eval->parsed() ||
         c.curves->parsed();
}

namespace {

// Thrown for an input the user gave (exit 2) as opposed to a failure to write (exit 1).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// For people: ten significant digits (61.8, 0.0004).
std::string Readable(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

std::string Full(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

const char* const kUnits[fuzzy::kNumInputs] = {"m", "m/s", "m", "m/s"};

fuzzy::Rulebase Read(const std::string& path) {
  try {
    return fuzzy::ReadRulebaseFile(path);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
}

nlohmann::ordered_json TrainingJson(const std::optional<fuzzy::RuleTraining>& t) {
  if (!t) return nullptr;
  return {{"iterations", t->iterations},
          {"converged", t->converged},
          {"height_error_m", t->height_error_m},
          {"velocity_error_m_s", t->velocity_error_m_s}};
}

std::string TrainingText(const fuzzy::RuleTraining& t) {
  char errors[96];
  std::snprintf(errors, sizeof errors, "%.4g m, %.4g m/s", t.height_error_m, t.velocity_error_m_s);
  return std::to_string(t.iterations) + " iterations, " +
         (t.converged ? "converged" : "NOT converged") + ", last errors " + errors;
}

std::string GridDigits(const fuzzy::Rulebase& rb) {
  std::string text;
  for (int i = 0; i < fuzzy::kNumInputs; ++i) {
    text += std::string(i ? ", " : "") + fuzzy::InputName(i) + " 1.." + std::to_string(rb.count(i));
  }
  return text;
}

int ShowRule(const fuzzy::Rulebase& rb, const RulebaseCommands& c, bool json, std::ostream& out) {
  const auto index = fuzzy::ParseRuleIndex(c.rule, rb.centres());
  if (!index) {
    throw UsageError("--rule " + c.rule + " is not a rule of " + c.file +
                     " (one digit per input: " + GridDigits(rb) + ")");
  }
  const fuzzy::Rule& rule = rb.rule(rb.Flat(*index));
  const auto premise = fuzzy::AsArray(rb.RuleCentre(*index));
  const fuzzy::ThrustAngles thrust = fuzzy::ToThrustAngles(rule.outputs);
  if (json) {
    nlohmann::ordered_json j;
    j["file"] = c.file;
    j["index"] = c.rule;
    for (int i = 0; i < fuzzy::kNumInputs; ++i) j["premise"][fuzzy::InputName(i)] = premise[i];
    j["thrust_comm_motor_rad"] = rule.outputs.thrust_comm_motor_rad;
    j["thrust_diff_motor_rad"] = rule.outputs.thrust_diff_motor_rad;
    j["thrust_thigh_motor_rad"] = thrust.thigh_motor_rad;
    j["thrust_shank_motor_rad"] = thrust.shank_motor_rad;
    j["training"] = TrainingJson(rule.training);
    out << j.dump(2) << "\n";
    return kExitOk;
  }
  out << "rule " << c.rule << " of " << c.file << "\n  if    ";
  for (int i = 0; i < fuzzy::kNumInputs; ++i) {
    out << (i ? ", " : "") << fuzzy::InputName(i) << " = " << Readable(premise[i]) << " "
        << kUnits[i];
  }
  out << "\n  then  theta_thr,comm = " << Readable(rule.outputs.thrust_comm_motor_rad)
      << " rad, theta_thr,diff = " << Readable(rule.outputs.thrust_diff_motor_rad)
      << " rad (motor side)\n"
      << "  thrust angles (Eq. 3.1-3.2): thigh " << Readable(thrust.thigh_motor_rad)
      << " rad, shank " << Readable(thrust.shank_motor_rad) << " rad (motor side)\n"
      << "  training: " << (rule.training ? TrainingText(*rule.training) : "none") << "\n";
  return kExitOk;
}

int Show(const RulebaseCommands& c, bool json, std::ostream& out) {
  const fuzzy::Rulebase rb = Read(c.file);
  if (!c.rule.empty()) return ShowRule(rb, c, json, out);
  int trained = 0, converged = 0;
  std::vector<int> not_converged;
  for (int flat = 0; flat < rb.size(); ++flat) {
    const auto& t = rb.rule(flat).training;
    if (!t) continue;
    ++trained;
    if (t->converged) {
      ++converged;
    } else {
      not_converged.push_back(flat);
    }
  }
  if (json) {
    nlohmann::ordered_json j;
    j["file"] = c.file;
    for (int i = 0; i < fuzzy::kNumInputs; ++i) {
      j["centres"][fuzzy::InputName(i)] = rb.centres().centres[i];
    }
    j["rules"] = rb.size();
    j["trained"] = trained;
    j["converged"] = converged;
    j["not_converged"] = nlohmann::ordered_json::array();
    for (const int flat : not_converged) {
      nlohmann::ordered_json r = TrainingJson(rb.rule(flat).training);
      r["index"] = fuzzy::ToString(rb.Index(flat));
      j["not_converged"].push_back(r);
    }
    j["metadata"] = rb.metadata_json().empty() ? nlohmann::ordered_json(nullptr)
                                               : nlohmann::ordered_json::parse(rb.metadata_json());
    out << j.dump(2) << "\n";
    return kExitOk;
  }
  out << "rulebase " << c.file << "\n  centres\n";
  for (int i = 0; i < fuzzy::kNumInputs; ++i) {
    out << "    " << fuzzy::InputName(i) << std::string(6 - std::strlen(fuzzy::InputName(i)), ' ');
    for (std::size_t k = 0; k < rb.centres().centres[i].size(); ++k) {
      out << (k ? ", " : "") << Readable(rb.centres().centres[i][k]);
    }
    out << " " << kUnits[i] << "\n";
  }
  out << "  rules     " << rb.size() << " (" << rb.count(0) << " x " << rb.count(1) << " x "
      << rb.count(2) << " x " << rb.count(3) << ")\n"
      << "  trained   " << trained << ", converged " << converged << ", never trained "
      << rb.size() - trained << "\n";
  if (!not_converged.empty()) {
    out << "  not converged:\n";
    for (const int flat : not_converged) {
      out << "    " << fuzzy::ToString(rb.Index(flat)) << "  "
          << TrainingText(*rb.rule(flat).training) << "\n";
    }
  }
  if (!rb.metadata_json().empty()) out << "  metadata  " << rb.metadata_json() << "\n";
  return kExitOk;
}

// What export and import wrote: the file and its rule count.
int ReportWritten(const std::string& path, int rules, bool json, std::ostream& out) {
  if (json) {
    out << nlohmann::ordered_json{{"written", path}, {"rules", rules}}.dump(2) << "\n";
  } else {
    out << "wrote " << path << " (" << rules << " rules)\n";
  }
  return kExitOk;
}

int Export(const RulebaseCommands& c, bool json, std::ostream& out) {
  const fuzzy::Rulebase rb = Read(c.file);
  std::string fll;
  try {
    fll = fuzzy::ExportFll(rb, c.engine_name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  fuzzy::WriteFileAtomically(c.fll_path, fll);
  return ReportWritten(c.fll_path, rb.size(), json, out);
}

int Import(const RulebaseCommands& c, bool json, std::ostream& out) {
  fuzzy::Rulebase rb{fuzzy::MembershipCentres{}};
  try {
    rb = fuzzy::ImportFll(fuzzy::ReadWholeFile(c.fll_path), c.fll_path);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  fuzzy::WriteRulebaseFile(c.out_path, rb);
  return ReportWritten(c.out_path, rb.size(), json, out);
}

// Four finite numbers from the tokens, or a message saying what is wrong.
std::optional<fuzzy::FuzzyInputs> ParseState(const std::vector<std::string>& tokens,
                                             std::string* problem) {
  if (tokens.size() != static_cast<std::size_t>(fuzzy::kNumInputs)) {
    *problem =
        "expected 4 numbers h_o v_o dh_d dv_d, found " + std::to_string(tokens.size()) + " fields";
    return std::nullopt;
  }
  std::array<double, fuzzy::kNumInputs> x{};
  for (int i = 0; i < fuzzy::kNumInputs; ++i) {
    const std::string& t = tokens[i];
    char* end = nullptr;
    x[i] = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(x[i])) {
      *problem = std::string(fuzzy::InputName(i)) + " \"" + t + "\" is not a finite number";
      return std::nullopt;
    }
  }
  return fuzzy::FromArray(x);
}

void PrintOutputs(const fuzzy::Rulebase& rb, const fuzzy::FuzzyInputs& state, bool json,
                  bool details, std::ostream& out) {
  const fuzzy::Inference inference = fuzzy::Infer(rb, state);
  const fuzzy::FuzzyOutputs& y = inference.outputs;
  if (!json) {
    out << Full(y.thrust_comm_motor_rad) << " " << Full(y.thrust_diff_motor_rad) << "\n";
    return;
  }
  nlohmann::ordered_json j;
  if (details) {
    const auto x = fuzzy::AsArray(state);
    for (int i = 0; i < fuzzy::kNumInputs; ++i) j["inputs"][fuzzy::InputName(i)] = x[i];
  }
  j["thrust_comm_motor_rad"] = y.thrust_comm_motor_rad;
  j["thrust_diff_motor_rad"] = y.thrust_diff_motor_rad;
  if (details) {
    const fuzzy::ThrustAngles t = fuzzy::ToThrustAngles(y);
    j["thrust_thigh_motor_rad"] = t.thigh_motor_rad;
    j["thrust_shank_motor_rad"] = t.shank_motor_rad;
    j["active"] = nlohmann::ordered_json::array();
    for (const fuzzy::ActiveRule& a : inference.active) {
      j["active"].push_back(
          {{"index", fuzzy::ToString(rb.Index(a.flat))}, {"certainty", a.certainty}});
    }
  }
  out << (details ? j.dump(2) : j.dump()) << "\n";
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> tokens;
  if (separator == ' ') {
    std::istringstream in(text);
    for (std::string t; in >> t;) tokens.push_back(t);
    return tokens;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    tokens.push_back(
        text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return tokens;
    start = end + 1;
  }
}

int Eval(const RulebaseCommands& c, bool json, std::istream& in, std::ostream& out) {
  const fuzzy::Rulebase rb = Read(c.file);
  std::string problem;
  if (!c.at.empty()) {
    const auto state = ParseState(Split(c.at, ','), &problem);
    if (!state) throw UsageError("--at " + c.at + ": " + problem);
    PrintOutputs(rb, *state, json, true, out);
    return kExitOk;
  }
  // Blank lines and lines starting with '#' are skipped; every other line is one state.
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto state = ParseState(Split(line, ' '), &problem);
    if (!state) {
      out.flush();
      throw UsageError("stdin line " + std::to_string(number) + ": " + problem);
    }
    PrintOutputs(rb, *state, json, false, out);
  }
  return kExitOk;
}

int Curves(const RulebaseCommands& c, bool json, std::ostream& out) {
  const fuzzy::Rulebase rb = Read(c.file);
  const FuzzyCurves curves = ComputeFuzzyCurves(rb);
  const clients::GnuplotPlot plot = FuzzyCurvesPlot(curves, "fuzzy curves of " + c.file);
  if (!c.data_path.empty()) fuzzy::WriteFileAtomically(c.data_path, plot.data.front().contents);
  clients::PlotPng(plot, c.plot_path);
  if (json) {
    out << nlohmann::ordered_json{{"plot", c.plot_path},
                                  {"data", c.data_path.empty()
                                               ? nlohmann::ordered_json(nullptr)
                                               : nlohmann::ordered_json(c.data_path)}}
               .dump(2)
        << "\n";
  } else {
    out << "wrote " << c.plot_path << (c.data_path.empty() ? "" : " and " + c.data_path) << "\n";
  }
  return kExitOk;
}

// On stderr; with --json also {"error": {"command", "message"}} on stdout.
int Report(const char* name, const std::string& message, bool json, std::ostream& out,
           std::ostream& err, int code) {
  err << "kurmetctl rulebase " << name << ": " << message << "\n";
  if (json) {
    out << nlohmann::ordered_json{{"error",
                                   {{"command", std::string("rulebase ") + name},
                                    {"message", message}}}}
               .dump(2)
        << "\n";
  }
  return code;
}

}  // namespace

int RunRulebase(const RulebaseCommands& c, bool json, std::istream& in, std::ostream& out,
                std::ostream& err) {
  const char* name = c.show->parsed()         ? "show"
                     : c.export_fll->parsed() ? "export"
                     : c.import_fll->parsed() ? "import"
                     : c.eval->parsed()       ? "eval"
                                              : "curves";
  try {
    if (c.show->parsed()) return Show(c, json, out);
    if (c.export_fll->parsed()) return Export(c, json, out);
    if (c.import_fll->parsed()) return Import(c, json, out);
    if (c.eval->parsed()) return Eval(c, json, in, out);
    return Curves(c, json, out);
  } catch (const UsageError& e) {
    return Report(name, e.what(), json, out, err, kExitUsage);
  } catch (const std::exception& e) {
    return Report(name, e.what(), json, out, err, kExitError);
  }
}

}  // namespace kurmet::ctl
