#include "control/fuzzy/rulebase_file.hpp"

#include <cmath>
#include <stdexcept>

#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/json_support.hpp"

namespace kurmet::control::fuzzy {

using detail::Json;
using detail::Number;
using detail::Quoted;

namespace {

std::optional<RuleTraining> ParseTraining(const Json& rule, const std::string& where,
                                          detail::Problems& problems) {
  const auto t = rule.find("training");
  if (t == rule.end() || t->is_null()) return std::nullopt;
  const std::string at = where + "/training";
  if (!t->is_object()) {
    problems.Add(at + ": must be an object");
    return std::nullopt;
  }
  detail::CheckKeys(*t, at, {"iterations", "converged", "height_error_m", "velocity_error_m_s"},
                    problems);
  RuleTraining training;
  const auto iterations = t->find("iterations");
  if (iterations == t->end() || !iterations->is_number_integer() ||
      iterations->get<long long>() < 0 || iterations->get<long long>() > 1'000'000'000) {
    problems.Add(at + ": \"iterations\" must be a non-negative integer");
  } else {
    training.iterations = iterations->get<int>();
  }
  const auto converged = t->find("converged");
  if (converged == t->end() || !converged->is_boolean()) {
    problems.Add(at + ": \"converged\" must be true or false");
  } else {
    training.converged = converged->get<bool>();
  }
  for (auto [key, value] : {std::pair{"height_error_m", &training.height_error_m},
                            std::pair{"velocity_error_m_s", &training.velocity_error_m_s}}) {
    const auto e = t->find(key);
    if (e == t->end() || e->is_null()) continue;  // not measured: NaN
    if (!e->is_number()) {
      problems.Add(at + ": " + Quoted(key) + " must be a number or null");
    } else {
      *value = e->get<double>();
    }
  }
  return training;
}

}  // namespace

Rulebase ParseRulebaseJson(std::string_view text, const std::string& source_name) {
  const Json doc = detail::ParseDocument(text, source_name);
  detail::Problems problems(source_name);
  detail::CheckHeader(doc, kRulebaseFormat, {"format", "version", "centres", "rules", "metadata"},
                      problems);
  Rulebase rulebase(detail::ParseCentres(doc, problems));
  if (const auto m = doc.find("metadata"); m != doc.end()) {
    if (!m->is_object()) {
      problems.Add("\"metadata\" must be an object");
    } else {
      rulebase.set_metadata_json(m->dump());
    }
  }
  const std::vector<int> seen_at = detail::ForEachRule(
      doc, rulebase, "of rules",
      {"index", "thrust_comm_motor_rad", "thrust_diff_motor_rad", "training"}, problems,
      [&](const detail::Json& r, int flat, const std::string& where) {
        Rule& rule = rulebase.mutable_rule(flat);
        const auto comm = detail::FiniteNumber(r, "thrust_comm_motor_rad", where, problems);
        const auto diff = detail::FiniteNumber(r, "thrust_diff_motor_rad", where, problems);
        if (comm && diff) rule.outputs = {*comm, *diff};
        rule.training = ParseTraining(r, where, problems);
      });
  std::vector<std::string> missing;
  for (int flat = 0; flat < rulebase.size(); ++flat) {
    if (seen_at[flat] < 0) missing.push_back(ToString(rulebase.Index(flat)));
  }
  if (!missing.empty()) {
    constexpr std::size_t kListed = 12;
    std::string list;
    for (std::size_t i = 0; i < std::min(kListed, missing.size()); ++i) {
      list += (i ? ", " : "") + missing[i];
    }
    if (missing.size() > kListed) list += ", ...";
    problems.Add(std::to_string(missing.size()) + " of " + std::to_string(rulebase.size()) +
                 (missing.size() == 1 ? " rule is" : " rules are") + " missing: " + list +
                 " (every rule must appear exactly once)");
  }
  problems.ThrowIfAny();
  return rulebase;
}

namespace {

std::string RuleLine(const Rulebase& rulebase, int flat) {
  const Rule& rule = rulebase.rule(flat);
  const std::string index = ToString(rulebase.Index(flat));
  for (const double x : {rule.outputs.thrust_comm_motor_rad, rule.outputs.thrust_diff_motor_rad}) {
    if (!std::isfinite(x)) {
      throw std::invalid_argument("rule " + index + " has a non-finite output");
    }
  }
  std::string line = "{\"index\": " + Quoted(index) +
                     ", \"thrust_comm_motor_rad\": " + Number(rule.outputs.thrust_comm_motor_rad) +
                     ", \"thrust_diff_motor_rad\": " + Number(rule.outputs.thrust_diff_motor_rad);
  if (const auto& t = rule.training) {
    if (std::isinf(t->height_error_m) || std::isinf(t->velocity_error_m_s)) {
      throw std::invalid_argument("rule " + index + " has an infinite training error");
    }
    line += ", \"training\": {\"iterations\": " + std::to_string(t->iterations) +
            ", \"converged\": " + (t->converged ? "true" : "false") +
            ", \"height_error_m\": " + Number(t->height_error_m) +
            ", \"velocity_error_m_s\": " + Number(t->velocity_error_m_s) + "}";
  }
  return line + "}";
}

// dump(2) of a nested value, indented to sit at depth one of the document.
std::string Indented(const Json& value) {
  std::string text;
  for (const char c : value.dump(2)) {
    text += c;
    if (c == '\n') text += "  ";
  }
  return text;
}

}  // namespace

std::string RulebaseToJson(const Rulebase& rulebase) {
  std::string text = "{\n  \"format\": " + Quoted(kRulebaseFormat) + ",\n  \"version\": 1,\n";
  text += detail::CentresText(rulebase.centres()) + ",\n  \"rules\": [\n";
  for (int flat = 0; flat < rulebase.size(); ++flat) {
    text += "    " + RuleLine(rulebase, flat) + (flat + 1 < rulebase.size() ? ",\n" : "\n");
  }
  text += "  ]";
  if (!rulebase.metadata_json().empty()) {
    Json metadata;
    try {
      metadata = Json::parse(rulebase.metadata_json());
    } catch (const Json::parse_error& e) {
      throw std::invalid_argument(std::string("rulebase metadata is not JSON: ") + e.what());
    }
    if (!metadata.is_object()) throw std::invalid_argument("rulebase metadata is not an object");
    text += ",\n  \"metadata\": " + Indented(metadata);
  }
  return text + "\n}\n";
}

Rulebase ReadRulebaseFile(const std::filesystem::path& path) {
  return ParseRulebaseJson(ReadWholeFile(path), path.string());
}

void WriteRulebaseFile(const std::filesystem::path& path, const Rulebase& rulebase) {
  WriteFileAtomically(path, RulebaseToJson(rulebase));
}

}  // namespace kurmet::control::fuzzy
