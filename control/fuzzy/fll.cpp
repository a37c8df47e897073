#include "control/fuzzy/fll.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "control/fuzzy/json_support.hpp"

namespace kurmet::control::fuzzy {
namespace {

constexpr int kNumOutputs = 2;
constexpr const char* kOutputNames[kNumOutputs] = {"thrust_comm_motor_rad",
                                                   "thrust_diff_motor_rad"};
constexpr const char* kInputDescriptions[kNumInputs] = {
    "torso height at this TOF (m)", "hop velocity (m/s)",
    "desired height at the next TOF minus h_o (m)",
    "desired velocity at the next TOF minus v_o (m/s)"};
constexpr const char* kOutputDescriptions[kNumOutputs] = {
    "common-mode thrust angle, motor side (rad)", "differential thrust angle, motor side (rad)"};
constexpr std::string_view kTrainingTag = "# kurmet-training:";
constexpr std::string_view kMetadataTag = "# kurmet-metadata:";

// Shortest text that reads back as the same double ("61.8", "nan", "1e-05").
std::string Num(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

std::optional<double> ParseNum(std::string_view text) {
  double x = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return x;
}

std::string TermName(int position) {
  return "mf" + std::to_string(position);
}

std::string_view Trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> Tokens(std::string_view s) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) tokens.push_back(s.substr(start, i - start));
  }
  return tokens;
}

int InputNamed(std::string_view name) {
  for (int i = 0; i < kNumInputs; ++i) {
    if (name == InputName(i)) return i;
  }
  return -1;
}

int OutputNamed(std::string_view name) {
  for (int o = 0; o < kNumOutputs; ++o) {
    if (name == kOutputNames[o]) return o;
  }
  return -1;
}

std::string TrainingComment(const std::string& index, const RuleTraining& t) {
  return std::string(kTrainingTag) + " " + index + " iterations=" + std::to_string(t.iterations) +
         " converged=" + (t.converged ? "true" : "false") +
         " height_error_m=" + Num(t.height_error_m) +
         " velocity_error_m_s=" + Num(t.velocity_error_m_s) + "\n";
}

}  // namespace

std::string ExportFll(const Rulebase& rulebase, std::string_view engine_name) {
  if (engine_name.empty() || engine_name.find_first_of("#\r\n") != std::string_view::npos) {
    throw std::invalid_argument("FLL engine name must be non-empty, without '#' or line breaks");
  }
  const MembershipCentres& m = rulebase.centres();
  std::string t =
      "# KURMET fuzzy hopping controller (thesis Sec. 3.4) in the FuzzyLite Language 6.0.\n"
      "# Written by kurmet; README \"FLL\" describes the mapping.\n";
  for (int flat = 0; flat < rulebase.size(); ++flat) {
    if (const auto& training = rulebase.rule(flat).training) {
      t += TrainingComment(ToString(rulebase.Index(flat)), *training);
    }
  }
  if (!rulebase.metadata_json().empty()) {
    detail::Json metadata;
    try {
      metadata = detail::Json::parse(rulebase.metadata_json());
    } catch (const detail::Json::parse_error& e) {
      throw std::invalid_argument(std::string("rulebase metadata is not JSON: ") + e.what());
    }
    if (!metadata.is_object()) throw std::invalid_argument("rulebase metadata is not an object");
    t += std::string(kMetadataTag) + " " + metadata.dump() + "\n";  // one line: \n is escaped
  }
  t += "Engine: " + std::string(engine_name) + "\n";
  t += "description: zero-order Takagi-Sugeno, product inference (Eq. 3.3), weighted average "
       "(Eq. 3.4)\n";
  for (int i = 0; i < kNumInputs; ++i) {
    const std::vector<double>& c = m.centres[i];
    const int n = static_cast<int>(c.size());
    t += std::string("InputVariable: ") + InputName(i) + "\n";
    t += std::string("  description: ") + kInputDescriptions[i] + "\n";
    t += "  enabled: true\n";
    t += "  range: " + Num(c.front()) + " " + Num(c.back()) + "\n";
    t += "  lock-range: false\n";
    // The outer functions saturate at 1 beyond the outer centres (Fig. 3.10).
    t += "  term: " + TermName(1) + " Ramp " + Num(c[1]) + " " + Num(c[0]) + "\n";
    for (int k = 1; k + 1 < n; ++k) {
      t += "  term: " + TermName(k + 1) + " Triangle " + Num(c[k - 1]) + " " + Num(c[k]) + " " +
           Num(c[k + 1]) + "\n";
    }
    t += "  term: " + TermName(n) + " Ramp " + Num(c[n - 2]) + " " + Num(c[n - 1]) + "\n";
  }
  for (int o = 0; o < kNumOutputs; ++o) {
    const auto value = [&](int flat) {
      const FuzzyOutputs& u = rulebase.rule(flat).outputs;
      const double x = o == 0 ? u.thrust_comm_motor_rad : u.thrust_diff_motor_rad;
      if (!std::isfinite(x)) {
        throw std::invalid_argument("rule " + ToString(rulebase.Index(flat)) +
                                    " has a non-finite output");
      }
      return x;
    };
    double low = value(0), high = value(0);
    for (int flat = 1; flat < rulebase.size(); ++flat) {
      low = std::min(low, value(flat));
      high = std::max(high, value(flat));
    }
    t += std::string("OutputVariable: ") + kOutputNames[o] + "\n";
    t += std::string("  description: ") + kOutputDescriptions[o] + "\n";
    t += "  enabled: true\n";
    t += "  range: " + Num(low) + " " + Num(high) + "\n";
    t += "  lock-range: false\n";
    t += "  aggregation: none\n";
    t += "  defuzzifier: WeightedAverage TakagiSugeno\n";
    t += "  default: nan\n";
    t += "  lock-previous: false\n";
    for (int flat = 0; flat < rulebase.size(); ++flat) {
      t += "  term: r" + ToString(rulebase.Index(flat)) + " Constant " + Num(value(flat)) + "\n";
    }
  }
  t += "RuleBlock: rules\n";
  t += "  description: one rule per combination of membership functions (Sec. 3.4)\n";
  t += "  enabled: true\n";
  t += "  conjunction: AlgebraicProduct\n";
  t += "  disjunction: none\n";
  t += "  implication: none\n";
  t += "  activation: General\n";
  for (int flat = 0; flat < rulebase.size(); ++flat) {
    const RuleIndex index = rulebase.Index(flat);
    const std::string r = "r" + ToString(index);
    t += "  rule: if ";
    for (int i = 0; i < kNumInputs; ++i) {
      t += std::string(i ? " and " : "") + InputName(i) + " is " + TermName(index.digit[i]);
    }
    t += std::string(" then ") + kOutputNames[0] + " is " + r + " and " + kOutputNames[1] + " is " +
         r + "\n";
  }
  return t;
}

namespace {

struct Term {
  int line = 0;
  std::string name;
  std::string kind;  // Triangle, Ramp, Constant, ...
  std::vector<double> parameters;
};

struct InputBlock {
  int line = 0;         // 0: not seen
  bool broken = false;  // a term line was reported: its grid is not derived
  std::vector<Term> terms;
};

struct OutputBlock {
  int line = 0;
  std::map<std::string, Term, std::less<>> constants;
};

struct RuleText {
  int line = 0;
  std::array<std::string, kNumInputs> input_terms;
  std::array<std::string, kNumOutputs> output_terms;
};

struct SpecialComment {
  int line = 0;
  std::string text;
};

class FllReader {
 public:
  FllReader(std::string_view text, const std::string& source) : problems_(source) {
    int number = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      ReadLine(++number, text.substr(start, end - start));
      start = end + 1;
    }
  }

  Rulebase Build();

 private:
  void Problem(int line, const std::string& what) {
    problems_.Add("line " + std::to_string(line) + ": " + what);
  }
  void ReadLine(int number, std::string_view raw);
  void ReadInputKey(int number, std::string_view key, std::string_view value);
  void ReadOutputKey(int number, std::string_view key, std::string_view value);
  void ReadRuleBlockKey(int number, std::string_view key, std::string_view value);
  std::optional<Term> ParseTerm(int number, std::string_view value);
  void ParseRule(int number, std::string_view value);
  void ExpectBoolean(int number, std::string_view key, std::string_view value, bool required);
  MembershipCentres CentresFromTerms();
  void ApplyTraining(Rulebase& rulebase);

  enum class Section { kNone, kEngine, kInput, kOutput, kRuleBlock, kSkipped };
  detail::Problems problems_;
  Section section_ = Section::kNone;
  int current_ = -1;  // the input or output of the section
  int engine_line_ = 0, rule_block_line_ = 0;
  std::array<InputBlock, kNumInputs> inputs_;
  std::array<OutputBlock, kNumOutputs> outputs_;
  std::vector<RuleText> rules_;
  std::vector<SpecialComment> training_, metadata_;
};

void FllReader::ReadLine(int number, std::string_view raw) {
  std::string_view line = Trim(raw);
  if (line.substr(0, kTrainingTag.size()) == kTrainingTag) {
    training_.push_back({number, std::string(Trim(line.substr(kTrainingTag.size())))});
    return;
  }
  if (line.substr(0, kMetadataTag.size()) == kMetadataTag) {
    metadata_.push_back({number, std::string(Trim(line.substr(kMetadataTag.size())))});
    return;
  }
  line = Trim(line.substr(0, line.find('#')));
  if (line.empty()) return;
  const std::size_t colon = line.find(':');
  if (colon == std::string_view::npos) {
    Problem(number, "expected \"key: value\", found \"" + std::string(line) + "\"");
    return;
  }
  const std::string_view key = Trim(line.substr(0, colon));
  const std::string_view value = Trim(line.substr(colon + 1));
  if (key == "Engine") {
    if (engine_line_)
      Problem(number, "a second Engine (the first at line " + std::to_string(engine_line_) + ")");
    engine_line_ = number;
    section_ = Section::kEngine;
    return;
  }
  if (key == "InputVariable" || key == "OutputVariable") {
    const bool input = key == "InputVariable";
    const int which = input ? InputNamed(value) : OutputNamed(value);
    section_ = Section::kSkipped;
    if (which < 0) {
      Problem(number, std::string("unknown ") + (input ? "input" : "output") + " variable \"" +
                          std::string(value) + "\" (expected " +
                          (input ? "h_o, v_o, dh_d, dv_d"
                                 : "thrust_comm_motor_rad, "
                                   "thrust_diff_motor_rad") +
                          ")");
      return;
    }
    int& seen = input ? inputs_[which].line : outputs_[which].line;
    if (seen) {
      Problem(number, "variable " + std::string(value) + " is defined twice (first at line " +
                          std::to_string(seen) + ")");
      return;
    }
    seen = number;
    section_ = input ? Section::kInput : Section::kOutput;
    current_ = which;
    return;
  }
  if (key == "RuleBlock") {
    section_ = Section::kSkipped;
    if (rule_block_line_) {
      Problem(number, "a second RuleBlock (the first at line " + std::to_string(rule_block_line_) +
                          "); the rulebase is one block");
      return;
    }
    rule_block_line_ = number;
    section_ = Section::kRuleBlock;
    return;
  }
  switch (section_) {
    case Section::kNone:
      Problem(number, "\"" + std::string(key) + "\" before the Engine line");
      break;
    case Section::kEngine:
      if (key != "description") Problem(number, "unknown Engine key \"" + std::string(key) + "\"");
      break;
    case Section::kInput:
      ReadInputKey(number, key, value);
      break;
    case Section::kOutput:
      ReadOutputKey(number, key, value);
      break;
    case Section::kRuleBlock:
      ReadRuleBlockKey(number, key, value);
      break;
    case Section::kSkipped:
      break;  // the section's header was reported
  }
}

void FllReader::ExpectBoolean(int number, std::string_view key, std::string_view value,
                              bool required) {
  if (value != "true" && value != "false") {
    Problem(number,
            std::string(key) + ": expected true or false, found \"" + std::string(value) + "\"");
  } else if ((value == "true") != required) {
    Problem(number, std::string(key) + ": only " + (required ? "true" : "false") +
                        " matches the controller");
  }
}

void FllReader::ReadInputKey(int number, std::string_view key, std::string_view value) {
  if (key == "description") return;
  if (key == "enabled") return ExpectBoolean(number, key, value, true);
  if (key == "lock-range") {
    // Clamping to the outer centres changes nothing: the outer functions saturate there.
    if (value != "true" && value != "false") ExpectBoolean(number, key, value, true);
    return;
  }
  if (key == "range") {
    const auto t = Tokens(value);
    if (t.size() != 2 || !ParseNum(t[0]) || !ParseNum(t[1])) {
      Problem(number, "range: expected two numbers");
    }
    return;
  }
  if (key == "term") {
    auto term = ParseTerm(number, value);
    if (term) {
      inputs_[current_].terms.push_back(std::move(*term));
    } else {
      inputs_[current_].broken = true;
    }
    return;
  }
  Problem(number, "unknown InputVariable key \"" + std::string(key) + "\"");
}

void FllReader::ReadOutputKey(int number, std::string_view key, std::string_view value) {
  if (key == "description") return;
  if (key == "enabled") return ExpectBoolean(number, key, value, true);
  if (key == "lock-range") return ExpectBoolean(number, key, value, false);
  if (key == "lock-previous") return ExpectBoolean(number, key, value, false);
  if (key == "range") {
    const auto t = Tokens(value);
    if (t.size() != 2 || !ParseNum(t[0]) || !ParseNum(t[1])) {
      Problem(number, "range: expected two numbers");
    }
    return;
  }
  if (key == "default") {
    if (!ParseNum(value)) Problem(number, "default: expected a number or nan");
    return;
  }
  if (key == "aggregation") {
    if (value != "none") Problem(number, "aggregation: only none matches the controller");
    return;
  }
  if (key == "defuzzifier") {
    const auto t = Tokens(value);
    if (t.empty() || t[0] != "WeightedAverage" ||
        (t.size() == 2 && t[1] != "TakagiSugeno" && t[1] != "Automatic") || t.size() > 2) {
      Problem(number,
              "defuzzifier: only WeightedAverage [TakagiSugeno] matches the controller "
              "(Eq. 3.4), found \"" +
                  std::string(value) + "\"");
    }
    return;
  }
  if (key == "term") {
    auto term = ParseTerm(number, value);
    if (!term) return;
    if (term->kind != "Constant" || term->parameters.size() != 1 ||
        !std::isfinite(term->parameters[0])) {
      Problem(number, "term " + term->name +
                          ": an output term must be \"Constant VALUE\" with a "
                          "finite value (a zero-order Sugeno singleton)");
      return;
    }
    auto& constants = outputs_[current_].constants;
    if (const auto it = constants.find(term->name); it != constants.end()) {
      Problem(number, "term " + term->name + " is defined twice (first at line " +
                          std::to_string(it->second.line) + ")");
      return;
    }
    constants.emplace(term->name, std::move(*term));
    return;
  }
  Problem(number, "unknown OutputVariable key \"" + std::string(key) + "\"");
}

void FllReader::ReadRuleBlockKey(int number, std::string_view key, std::string_view value) {
  if (key == "description") return;
  if (key == "enabled") return ExpectBoolean(number, key, value, true);
  if (key == "disjunction" || key == "implication") return;  // unused: no "or", constant terms
  if (key == "conjunction") {
    if (value != "AlgebraicProduct") {
      Problem(number,
              "conjunction: only AlgebraicProduct matches the controller (Eq. 3.3), found "
              "\"" +
                  std::string(value) + "\"");
    }
    return;
  }
  if (key == "activation") {
    if (value != "General") {
      Problem(number, "activation: only General matches the controller, found \"" +
                          std::string(value) + "\"");
    }
    return;
  }
  if (key == "rule") return ParseRule(number, value);
  Problem(number, "unknown RuleBlock key \"" + std::string(key) + "\"");
}

std::optional<Term> FllReader::ParseTerm(int number, std::string_view value) {
  const auto t = Tokens(value);
  if (t.size() < 2) {
    Problem(number,
            "term: expected \"NAME CLASS PARAMETERS...\", found \"" + std::string(value) + "\"");
    return std::nullopt;
  }
  Term term{number, std::string(t[0]), std::string(t[1]), {}};
  for (std::size_t k = 2; k < t.size(); ++k) {
    const auto x = ParseNum(t[k]);
    if (!x) {
      Problem(number,
              "term " + term.name + ": parameter \"" + std::string(t[k]) + "\" is not a number");
      return std::nullopt;
    }
    term.parameters.push_back(*x);
  }
  return term;
}

void FllReader::ParseRule(int number, std::string_view value) {
  const auto t = Tokens(value);
  RuleText rule;
  rule.line = number;
  std::size_t p = 0;
  const auto fail = [&](const std::string& what) {
    Problem(number, "rule: " + what +
                        " (expected \"if h_o is T and v_o is T and dh_d is T and "
                        "dv_d is T then thrust_comm_motor_rad is T and "
                        "thrust_diff_motor_rad is T\")");
  };
  if (t.empty() || t[0] != "if") return fail("must start with \"if\"");
  ++p;
  std::array<bool, kNumInputs> has_input{};
  std::array<bool, kNumOutputs> has_output{};
  for (bool consequent = false;;) {
    if (p + 2 >= t.size() || t[p + 1] != "is") {
      return fail("expected \"VARIABLE is TERM\" at word " + std::to_string(p + 1));
    }
    const std::string_view variable = t[p], term = t[p + 2];
    const int which = consequent ? OutputNamed(variable) : InputNamed(variable);
    if (which < 0) {
      return fail("unknown " + std::string(consequent ? "output" : "input") + " variable \"" +
                  std::string(variable) + "\"");
    }
    bool& seen = consequent ? has_output[which] : has_input[which];
    if (seen) return fail(std::string(variable) + " appears twice");
    seen = true;
    (consequent ? rule.output_terms[which] : rule.input_terms[which]) = std::string(term);
    p += 3;
    if (p == t.size()) {
      if (!consequent) return fail("no \"then\"");
      break;
    }
    if (t[p] == "and") {
      ++p;
      continue;
    }
    if (!consequent && t[p] == "then") {
      consequent = true;
      ++p;
      continue;
    }
    if (consequent && t[p] == "with") {
      const auto weight = p + 2 == t.size() ? ParseNum(t[p + 1]) : std::nullopt;
      if (!weight || *weight != 1.0) return fail("only the weight 1 matches the controller");
      break;
    }
    return fail("unexpected \"" + std::string(t[p]) + "\" (hedges and \"or\" are not supported)");
  }
  for (int i = 0; i < kNumInputs; ++i) {
    if (!has_input[i]) return fail(std::string("no term for ") + InputName(i));
  }
  for (int o = 0; o < kNumOutputs; ++o) {
    if (!has_output[o]) return fail(std::string("no term for ") + kOutputNames[o]);
  }
  rules_.push_back(std::move(rule));
}

MembershipCentres FllReader::CentresFromTerms() {
  MembershipCentres centres;
  for (int i = 0; i < kNumInputs; ++i) {
    const InputBlock& block = inputs_[i];
    const std::string name = InputName(i);
    std::vector<double>& c = centres.centres[i];
    c.clear();
    if (!block.line) {
      problems_.Add(std::string("input variable ") + name + " is missing");
      continue;
    }
    if (block.broken) continue;
    const int n = static_cast<int>(block.terms.size());
    if (n < 2 || n > kMaxCentres) {
      Problem(block.line, name + " has " + std::to_string(n) + " terms, need 2 to 9");
      continue;
    }
    // The centre of each term: where its certainty is 1 (the Ramp's end, the Triangle's peak).
    bool shape_ok = true;
    for (int k = 0; k < n; ++k) {
      const Term& term = block.terms[k];
      const bool outer = k == 0 || k == n - 1;
      const std::size_t count = outer ? 2 : 3;
      const bool has_unit_height =
          term.parameters.size() == count ||
          (term.parameters.size() == count + 1 && term.parameters[count] == 1.0);
      if (term.kind != (outer ? "Ramp" : "Triangle") || !has_unit_height) {
        Problem(term.line, name + " term " + term.name + ": expected " +
                               (outer ? "\"Ramp START END\" (the outer functions saturate)"
                                      : "\"Triangle A B C\"") +
                               ", found " + term.kind + " with " +
                               std::to_string(term.parameters.size()) + " parameters");
        shape_ok = false;
        continue;
      }
      c.push_back(term.parameters[1]);  // a Ramp's end, a Triangle's peak
    }
    if (!shape_ok) continue;
    for (const std::string& p : CheckCentres(centres)) {
      if (p.rfind(name + ":", 0) == 0) {
        Problem(block.line, p);
        shape_ok = false;
      }
    }
    if (!shape_ok) continue;
    // Each function reaches zero at its neighbours' centres (Sec. 3.4).
    for (int k = 0; k < n; ++k) {
      const Term& term = block.terms[k];
      const bool ok = k == 0 ? term.parameters[0] == c[1]
                      : k == n - 1
                          ? term.parameters[0] == c[n - 2]
                          : term.parameters[0] == c[k - 1] && term.parameters[2] == c[k + 1];
      if (!ok) {
        Problem(term.line, name + " term " + term.name +
                               ": its feet must be the neighbouring terms' centres (the "
                               "controller's triangles reach zero there)");
      }
      for (int j = 0; j < k; ++j) {
        if (block.terms[j].name == term.name) {
          Problem(term.line, name + " term " + term.name + " is defined twice");
        }
      }
    }
  }
  return centres;
}

void FllReader::ApplyTraining(Rulebase& rulebase) {
  std::vector<int> seen(static_cast<std::size_t>(rulebase.size()), 0);
  for (const SpecialComment& c : training_) {
    const auto t = Tokens(c.text);
    const auto index = t.empty() ? std::nullopt : ParseRuleIndex(t[0], rulebase.centres());
    if (!index) {
      Problem(c.line, "kurmet-training: expected a rule index of this grid first");
      continue;
    }
    const int flat = rulebase.Flat(*index);
    if (seen[flat]) {
      Problem(c.line, "kurmet-training: rule " + std::string(t[0]) +
                          " has a training record already (line " + std::to_string(seen[flat]) +
                          ")");
      continue;
    }
    seen[flat] = c.line;
    RuleTraining training;
    std::array<bool, 4> has{};
    bool ok = t.size() == 5;
    for (std::size_t k = 1; ok && k < t.size(); ++k) {
      const std::size_t eq = t[k].find('=');
      const std::string_view key = t[k].substr(0, eq);
      const std::string_view v = eq == std::string_view::npos ? "" : t[k].substr(eq + 1);
      if (key == "iterations" && !has[0]) {
        int n = 0;
        const auto [end, error] = std::from_chars(v.data(), v.data() + v.size(), n);
        ok = error == std::errc() && end == v.data() + v.size() && n >= 0;
        training.iterations = n;
        has[0] = true;
      } else if (key == "converged" && !has[1] && (v == "true" || v == "false")) {
        training.converged = v == "true";
        has[1] = true;
      } else if ((key == "height_error_m" && !has[2]) || (key == "velocity_error_m_s" && !has[3])) {
        const auto x = ParseNum(v);
        ok = x && !std::isinf(*x);
        (key == "height_error_m" ? training.height_error_m : training.velocity_error_m_s) =
            x.value_or(0);
        has[key == "height_error_m" ? 2 : 3] = true;
      } else {
        ok = false;
      }
    }
    if (!ok) {
      Problem(c.line,
              "kurmet-training: expected \"INDEX iterations=N converged=true|false "
              "height_error_m=X velocity_error_m_s=X\"");
      continue;
    }
    rulebase.mutable_rule(flat).training = training;
  }
  if (metadata_.size() > 1) Problem(metadata_[1].line, "kurmet-metadata: given twice");
  if (!metadata_.empty()) {
    try {
      const detail::Json metadata = detail::Json::parse(metadata_[0].text);
      if (!metadata.is_object()) throw std::invalid_argument("not an object");
      rulebase.set_metadata_json(metadata.dump());
    } catch (const std::exception& e) {
      Problem(metadata_[0].line, std::string("kurmet-metadata: not a JSON object: ") + e.what());
    }
  }
}

Rulebase FllReader::Build() {
  if (!engine_line_) problems_.Add("no Engine line");
  if (!rule_block_line_) problems_.Add("no RuleBlock");
  for (int o = 0; o < kNumOutputs; ++o) {
    if (!outputs_[o].line) {
      problems_.Add(std::string("output variable ") + kOutputNames[o] + " is missing");
    }
  }
  const MembershipCentres centres = CentresFromTerms();
  problems_.ThrowIfAny();  // the rules need the grid
  Rulebase rulebase(centres);
  std::vector<int> seen(static_cast<std::size_t>(rulebase.size()), 0);
  for (const RuleText& r : rules_) {
    RuleIndex index;
    bool ok = true;
    for (int i = 0; i < kNumInputs; ++i) {
      const auto& terms = inputs_[i].terms;
      const auto it = std::find_if(terms.begin(), terms.end(),
                                   [&](const Term& t) { return t.name == r.input_terms[i]; });
      if (it == terms.end()) {
        Problem(r.line,
                std::string("rule: ") + InputName(i) + " has no term \"" + r.input_terms[i] + "\"");
        ok = false;
      }
      index.digit[i] = static_cast<int>(it - terms.begin()) + 1;
    }
    if (!ok) continue;
    const std::string name = ToString(index);
    const int flat = rulebase.Flat(index);
    if (seen[flat]) {
      Problem(r.line, "rule " + name + " is given twice (first at line " +
                          std::to_string(seen[flat]) + ")");
      continue;
    }
    seen[flat] = r.line;
    std::array<double, kNumOutputs> u{};
    for (int o = 0; o < kNumOutputs; ++o) {
      const auto it = outputs_[o].constants.find(r.output_terms[o]);
      if (it == outputs_[o].constants.end()) {
        Problem(r.line, "rule " + name + ": " + kOutputNames[o] + " has no term \"" +
                            r.output_terms[o] + "\"");
        ok = false;
        continue;
      }
      u[o] = it->second.parameters[0];
    }
    if (ok) rulebase.mutable_rule(flat).outputs = {u[0], u[1]};
  }
  std::vector<std::string> missing;
  for (int flat = 0; flat < rulebase.size(); ++flat) {
    if (!seen[flat]) missing.push_back(ToString(rulebase.Index(flat)));
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < std::min<std::size_t>(12, missing.size()); ++k) {
      list += (k ? ", " : "") + missing[k];
    }
    if (missing.size() > 12) list += ", ...";
    problems_.Add(std::to_string(missing.size()) + " of " + std::to_string(rulebase.size()) +
                  (missing.size() == 1 ? " rule is" : " rules are") + " missing: " + list +
                  " (every rule must appear exactly once)");
  }
  ApplyTraining(rulebase);
  problems_.ThrowIfAny();
  return rulebase;
}

}  // namespace

Rulebase ImportFll(std::string_view text, const std::string& source_name) {
  return FllReader(text, source_name).Build();
}

}  // namespace kurmet::control::fuzzy
