// What the rulebase and adaptation file formats share: parsing with errors that name the
// place (JSON pointer, rule index), the centres object, and number formatting that
// round-trips. Internal to control/fuzzy.
#pragma once

#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "control/fuzzy/membership.hpp"
#include "control/fuzzy/rulebase.hpp"

namespace kurmet::control::fuzzy::detail {

using Json = nlohmann::ordered_json;  // keeps the key order of free-form metadata

/// Collects every problem of a file; Throw() reports them all, naming the source.
class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}
  void Add(std::string problem) { problems_.push_back(std::move(problem)); }
  bool empty() const { return problems_.empty(); }
  /// Throws std::runtime_error "SOURCE: problem" or "SOURCE: N problems:\n  ..." if any.
  void ThrowIfAny() const;
  [[noreturn]] void Throw(std::string problem);

 private:
  std::string source_;
  std::vector<std::string> problems_;
};

/// Parses text; a syntax error names the line and column and, if it sits inside a rule
/// object, the rule's index.
Json ParseDocument(std::string_view text, const std::string& source);

/// Checks "format" and "version" (version must be 1) and that only the allowed top-level
/// keys appear; throws through problems if not.
void CheckHeader(const Json& doc, std::string_view format,
                 std::initializer_list<std::string_view> allowed_keys, Problems& problems);

/// Adds "unknown key" problems for keys of object at pointer not in allowed.
void CheckKeys(const Json& object, const std::string& pointer,
               std::initializer_list<std::string_view> allowed, Problems& problems);

/// The "centres" object: one array per input name, validated by CheckCentres. Throws
/// through problems if missing or invalid.
MembershipCentres ParseCentres(const Json& doc, Problems& problems);

/// A finite number at object[key]; adds a problem (with where) and returns nullopt if not.
std::optional<double> FiniteNumber(const Json& object, const char* key, const std::string& where,
                                   Problems& problems);

/// "/rules/3 (rule 2421)" or "/rules/3"
std::string RuleWhere(std::size_t position, const std::string& index_text);

/// Visits each entry of doc["rules"] (which must be an array; rules_what says of what, for
/// the message): an object with only the allowed keys, whose "index" is a rule of grid,
/// listed once. visit(entry, flat, where) reads each such entry. Returns, by flat index, the
/// position each rule was listed at (-1: not listed).
std::vector<int> ForEachRule(
    const Json& doc, const Rulebase& grid, std::string_view rules_what,
    std::initializer_list<std::string_view> allowed, Problems& problems,
    const std::function<void(const Json& entry, int flat, const std::string& where)>& visit);

/// Shortest text that reads back as the same double; NaN and infinities as null.
std::string Number(double x);
/// The "centres" member as lines indented by two spaces, without a trailing comma.
std::string CentresText(const MembershipCentres& centres);
/// A JSON string literal.
std::string Quoted(std::string_view text);

}  // namespace kurmet::control::fuzzy::detail
