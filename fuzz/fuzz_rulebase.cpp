// The rulebase reader (control/fuzzy/rulebase_file.hpp, kurmet.rulebase JSON: a file, or a
// request's rulebase_json) on any text: it returns a rulebase or throws std::runtime_error,
// and what it accepts is written back and read again to the same text (the format's
// round trip is exact).
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "control/fuzzy/rulebase_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kurmet::control::fuzzy;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<Rulebase> rulebase;
  try {
    rulebase.emplace(ParseRulebaseJson(text, "fuzz"));
  } catch (const std::runtime_error&) {
    return 0;
  }
  const std::string written = RulebaseToJson(*rulebase);
  if (RulebaseToJson(ParseRulebaseJson(written, "written")) != written) std::abort();
  return 0;
}
