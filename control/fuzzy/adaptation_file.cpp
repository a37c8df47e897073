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
  detail::ForEachRule(
      doc, grid, "(of the adapted rules only)",
      {"index", "thrust_comm_offset_motor_rad", "thrust_diff_offset_motor_rad", "updates"},
      problems, [&](const detail::Json& r, int flat, const std::string& where) {
        const auto comm = detail::FiniteNumber(r, "thrust_comm_offset_motor_rad", where, problems);
        const auto diff = detail::FiniteNumber(r, "thrust_diff_offset_motor_rad", where, problems);
        const auto updates = r.find("updates");
        if (updates == r.end() || !updates->is_number_integer() || updates->get<long long>() < 1 ||
            updates->get<long long>() > 1'000'000'000) {
          problems.Add(where +
                       ": \"updates\" must be an integer >= 1 (only adapted rules are "
                       "listed)");
          return;
        }
        if (comm && diff) adaptation.Set(flat, {*comm, *diff}, updates->get<int>());
      });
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
