// The FLL export and the project's own FLL reader (control/fuzzy/fll.hpp); the cross-check
// against fuzzylite itself is fuzzylite_check_test.cpp.
#include <gtest/gtest.h>

#include "control/fuzzy/fll.hpp"
#include "tests/control/fuzzy_test_support.hpp"

namespace kurmet::control::fuzzy {
namespace {

using testing::ErrorOf;
using testing::ExpectSameRulebase;
using testing::Has;
using testing::RandomRulebase;

// The lines the mapping of fll.hpp prescribes, written out by hand for Table 3.3.
TEST(FuzzyFll, ExportHasTheDocumentedMapping) {
  Rulebase rb{MembershipCentres{}};
  rb.mutable_rule(rb.Flat(RuleIndex{{2, 4, 2, 2}})).outputs = {61.8, 7.4};
  const std::string fll = ExportFll(rb, "kurmet_test");
  for (const char* line : {
           "\nEngine: kurmet_test\n",
           "\nInputVariable: v_o\n",
           "\n  range: -0.6 0.6\n",
           "\n  term: mf1 Ramp -0.4 -0.6\n",
           "\n  term: mf4 Triangle -0.2 0 0.2\n",
           "\n  term: mf7 Ramp 0.4 0.6\n",
           "\n  term: mf3 Ramp 0.58 0.62\n",
           "\nOutputVariable: thrust_comm_motor_rad\n",
           "\n  defuzzifier: WeightedAverage TakagiSugeno\n",
           "\n  default: nan\n",
           "\n  term: r2422 Constant 61.8\n",
           "\n  term: r2422 Constant 7.4\n",
           "\n  conjunction: AlgebraicProduct\n",
           "\n  activation: General\n",
           "\n  rule: if h_o is mf2 and v_o is mf4 and dh_d is mf2 and dv_d is mf2 then "
           "thrust_comm_motor_rad is r2422 and thrust_diff_motor_rad is r2422\n",
       }) {
    EXPECT_TRUE(Has(fll, line)) << "missing: " << line;
  }
}

TEST(FuzzyFll, ImportOfExportIsExact) {
  const Rulebase rb = RandomRulebase(11);
  const std::string fll = ExportFll(rb);
  EXPECT_TRUE(Has(fll, "\n# kurmet-training: 1111 iterations="));
  EXPECT_TRUE(Has(fll, "\n# kurmet-metadata: {\"trained_by\":\"test\""));
  ExpectSameRulebase(rb, ImportFll(fll, "rb.fll"));
  // Another grid: unequal spacing, two to five functions per input.
  MembershipCentres m;
  m.centres = {{{0.5, 0.6}, {-0.5, -0.1, 0.0, 0.35, 0.5}, {-0.03, 0.0, 0.01}, {-0.2, 0.2}}};
  const Rulebase other = RandomRulebase(12, m, false);
  ExpectSameRulebase(other, ImportFll(ExportFll(other), "other.fll"));
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

int LineOf(const std::vector<std::string>& lines, const std::string& prefix) {
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].rfind(prefix, 0) == 0) return static_cast<int>(k) + 1;
  }
  ADD_FAILURE() << "no line " << prefix;
  return 0;
}

std::string ImportError(const std::vector<std::string>& lines) {
  return ErrorOf([&] { (void)ImportFll(Join(lines), "rb.fll"); });
}

TEST(FuzzyFll, BadLineIsNamed) {
  auto lines = Lines(ExportFll(Rulebase{MembershipCentres{}}));
  const int at = LineOf(lines, "InputVariable: v_o") + 2;
  lines.insert(lines.begin() + at - 1, "  this line has no colon");
  const std::string e = ImportError(lines);
  EXPECT_TRUE(Has(e, "rb.fll: line " + std::to_string(at) + ": expected \"key: value\"")) << e;
}

TEST(FuzzyFll, MissingAndDuplicateRulesAreNamed) {
  auto lines = Lines(ExportFll(RandomRulebase(5)));
  const int rule =
      LineOf(lines, "  rule: if h_o is mf2 and v_o is mf4 and dh_d is mf2 and dv_d is mf1 ");
  lines.erase(lines.begin() + rule - 1);
  std::string e = ImportError(lines);
  EXPECT_TRUE(Has(e, "rb.fll: 1 of 189 rule is missing: 2421")) << e;
  // The rule 2422 twice, in the place of 2421 and its own.
  const std::string copy = lines[static_cast<std::size_t>(rule - 1)];
  lines.insert(lines.begin() + rule - 1, copy);
  e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(rule + 1) +
                         ": rule 2422 is given twice (first at "
                         "line " +
                         std::to_string(rule) + ")"))
      << e;
  EXPECT_TRUE(Has(e, "missing: 2421")) << e;
}

TEST(FuzzyFll, WhatTheControllerCannotRepresentIsNamed) {
  const auto base = Lines(ExportFll(Rulebase{MembershipCentres{}}));
  auto lines = base;
  int at = LineOf(lines, "  conjunction:");
  lines[at - 1] = "  conjunction: Minimum";
  std::string e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(at) + ": conjunction: only AlgebraicProduct")) << e;

  lines = base;
  at = LineOf(lines, "  term: mf4 Triangle -0.2 0 0.2");
  lines[at - 1] = "  term: mf4 Triangle -0.2 0 0.3";
  e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(at) + ": v_o term mf4: its feet")) << e;

  lines = base;
  at = LineOf(lines, "  term: mf1 Ramp -0.4 -0.6");
  lines[at - 1] = "  term: mf1 Triangle -0.8 -0.6 -0.4";
  e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(at) + ": v_o term mf1: expected \"Ramp")) << e;

  lines = base;
  at = LineOf(lines, "  rule: if h_o is mf1 and v_o is mf1 and dh_d is mf1 and dv_d is mf1");
  lines[at - 1] =
      "  rule: if h_o is mf1 and v_o is mf9 and dh_d is mf1 and dv_d is mf1 then "
      "thrust_comm_motor_rad is r1111 and thrust_diff_motor_rad is r1111";
  e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(at) + ": rule: v_o has no term \"mf9\"")) << e;

  lines = base;
  lines[at - 1] = "  rule: if h_o is mf1 or v_o is mf1 then thrust_comm_motor_rad is r1111";
  e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(at) + ": rule: unexpected \"or\"")) << e;

  lines = base;
  at = LineOf(lines, "  term: r2422 Constant");
  lines[at - 1] = "  term: r2422 Constant nan";
  e = ImportError(lines);
  EXPECT_TRUE(Has(e, "line " + std::to_string(at) + ": term r2422: an output term must be")) << e;
}

}  // namespace
}  // namespace kurmet::control::fuzzy
