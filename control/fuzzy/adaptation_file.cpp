// The adaptation file of control/fuzzy/adaptation.hpp: JSON, backup, atomic write.
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/json_support.hpp"

namespace kurmet::control::fuzzy {

using detail::Json;

Adaptation ParseAdaptationJson(std::string_view text, const std::string& source_name) {
  const Json doc = detail::ParseDocument(text, source_name);
  detail::Problems problems(source_name);
  detail::CheckHeader(doc, kAdaptationFormat, {"format", "version", "centres", "rules"}, problems);
  Adaptation adaptation(detail::ParseCentres(doc, problems));
  const Rulebase grid(adaptation.centres());  // for the rule indices
  const auto rules = doc.find("rules");
  if (rules == doc.end() || !rules->is_array()) {
    problems.Throw("\"rules\" must be an array (of the adapted rules only)");
  }
  std::vector<int> seen_at(static_cast<std::size_t>(grid.size()), -1);
  for (std::size_t p = 0; p < rules->size(); ++p) {
    const Json& r = (*rules)[p];
    if (!r.is_object()) {
      problems.Add(detail::RuleWhere(p, "") + ": a rule must be an object");
      continue;
    }
    const auto index_value = r.find("index");
    const std::string index_text =
        index_value != r.end() && index_value->is_string() ? index_value->get<std::string>() : "";
    const std::string where = detail::RuleWhere(p, index_text);
    detail::CheckKeys(
        r, where,
        {"index", "thrust_comm_offset_motor_rad", "thrust_diff_offset_motor_rad", "updates"},
        problems);
    const std::optional<RuleIndex> index = ParseRuleIndex(index_text, grid.centres());
    if (!index) {
      problems.Add(where + ": \"index\" " +
                   (index_value == r.end() ? std::string("is missing") : index_value->dump()) +
                   " is not a rule of this grid");
      continue;
    }
    const int flat = grid.Flat(*index);
    if (seen_at[flat] >= 0) {
      problems.Add(where + ": rule " + index_text + " appears twice (first at /rules/" +
                   std::to_string(seen_at[flat]) + ")");
      continue;
    }
    seen_at[flat] = static_cast<int>(p);
    const auto comm = detail::FiniteNumber(r, "thrust_comm_offset_motor_rad", where, problems);
    const auto diff = detail::FiniteNumber(r, "thrust_diff_offset_motor_rad", where, problems);
    const auto updates = r.find("updates");
    if (updates == r.end() || !updates->is_number_integer() || updates->get<long long>() < 1 ||
        updates->get<long long>() > 1'000'000'000) {
      problems.Add(where +
                   ": \"updates\" must be an integer >= 1 (only adapted rules are "
                   "listed)");
      continue;
    }
    if (comm && diff) adaptation.Set(flat, {*comm, *diff}, updates->get<int>());
  }
  problems.ThrowIfAny();
  return adaptation;
}

std::string AdaptationToJson(const Adaptation& adaptation) {
  const Rulebase grid(adaptation.centres());
  std::string text = "{\n  \"format\": " + detail::Quoted(kAdaptationFormat) +
                     ",\n  \"version\": 1,\n" + detail::CentresText(adaptation.centres()) +
                     ",\n  \"rules\": [";
  bool first = true;
  for (int flat = 0; flat < adaptation.size(); ++flat) {
    if (adaptation.updates(flat) == 0) continue;
    const FuzzyOutputs u = adaptation.offset(flat);
    const std::string index = ToString(grid.Index(flat));
    if (!std::isfinite(u.thrust_comm_motor_rad) || !std::isfinite(u.thrust_diff_motor_rad)) {
      throw std::invalid_argument("adaptation of rule " + index + " is not finite");
    }
    text += std::string(first ? "\n" : ",\n") + "    {\"index\": " + detail::Quoted(index) +
            ", \"thrust_comm_offset_motor_rad\": " + detail::Number(u.thrust_comm_motor_rad) +
            ", \"thrust_diff_offset_motor_rad\": " + detail::Number(u.thrust_diff_motor_rad) +
            ", \"updates\": " + std::to_string(adaptation.updates(flat)) + "}";
    first = false;
  }
  return text + (first ? "]\n}\n" : "\n  ]\n}\n");
}

Adaptation ReadAdaptationFile(const std::filesystem::path& path, const MembershipCentres& centres) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) return Adaptation(centres);
  Adaptation adaptation = ParseAdaptationJson(ReadWholeFile(path), path.string());
  if (!(adaptation.centres() == centres)) {
    throw std::runtime_error(path.string() +
                             ": its membership centres differ from the rulebase's: the "
                             "adaptation belongs to another rulebase");
  }
  return adaptation;
}

std::filesystem::path AdaptationBackupPath(const std::filesystem::path& path) {
  return std::filesystem::path(path.string() + ".bak");
}

void WriteAdaptationFile(const std::filesystem::path& path, const Adaptation& adaptation) {
  const std::string text = AdaptationToJson(adaptation);  // fails before touching any file
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() != std::filesystem::file_type::not_found) {
    // Through the same durable path as the file itself: after a crash the backup is whole.
    std::string previous;
    try {
      previous = ReadWholeFile(path);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot back up the adaptation file: ") + e.what());
    }
    WriteFileAtomically(AdaptationBackupPath(path), previous);
  }
  WriteFileAtomically(path, text);
}

}  // namespace kurmet::control::fuzzy
