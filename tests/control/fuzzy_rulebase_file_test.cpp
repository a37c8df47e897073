// The rulebase file (control/fuzzy/rulebase_file.hpp): exact round trip, a hand-written file,
// and errors that name the file and the rule.
#include <gtest/gtest.h>

#include <fstream>

#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "tests/control/fuzzy_test_support.hpp"

namespace kurmet::control::fuzzy {
namespace {

using testing::ErrorOf;
using testing::ExpectSameRulebase;
using testing::Has;
using testing::RandomRulebase;

TEST(FuzzyRulebaseFile, RoundTripIsExactAndStable) {
  const Rulebase rb = RandomRulebase(1);
  const std::string text = RulebaseToJson(rb);
  const Rulebase back = ParseRulebaseJson(text, "memory");
  ExpectSameRulebase(rb, back);
  EXPECT_EQ(RulebaseToJson(back), text);
  // One line per rule, in flat order.
  EXPECT_NE(text.find("\n    {\"index\": \"1111\", "), std::string::npos);
  EXPECT_LT(text.find("\"2421\""), text.find("\"2422\""));
}

TEST(FuzzyRulebaseFile, RoundTripWithoutMetadataOrTraining) {
  const Rulebase rb{MembershipCentres{}};
  const std::string text = RulebaseToJson(rb);
  EXPECT_EQ(text.find("metadata"), std::string::npos);
  EXPECT_EQ(text.find("training"), std::string::npos);
  ExpectSameRulebase(rb, ParseRulebaseJson(text, "memory"));
}

// A 2 x 2 x 2 x 2 grid written by hand (16 rules, given out of order); values checked against
// the file, not against the writer.
std::string HandWritten() {
  std::string rules;
  for (int h = 1; h <= 2; ++h) {
    for (int v = 1; v <= 2; ++v) {
      for (int dh = 1; dh <= 2; ++dh) {
        for (int dv = 2; dv >= 1; --dv) {
          const std::string index = std::to_string(h * 1000 + v * 100 + dh * 10 + dv);
          rules += std::string(rules.empty() ? "" : ",\n") + R"({"index": ")" + index +
                   R"(", "thrust_comm_motor_rad": )" + index + R"(, "thrust_diff_motor_rad": -)" +
                   index + ".5";
          if (index == "2121") {
            rules += R"(, "training": {"iterations": 17, "converged": false, )"
                     R"("height_error_m": 0.002, "velocity_error_m_s": null})";
          }
          rules += "}";
        }
      }
    }
  }
  return R"({"format": "kurmet.rulebase", "version": 1,
  "centres": {"h_o": [0.5, 0.6], "v_o": [-0.5, 0.5], "dh_d": [-0.01, 0.01], "dv_d": [-0.1, 0.1]},
  "metadata": {"z": 1, "a": [true, null]},
  "rules": [
)" + rules +
         "\n]}\n";
}

TEST(FuzzyRulebaseFile, ReadsAHandWrittenFile) {
  const Rulebase rb = ParseRulebaseJson(HandWritten(), "hand.json");
  EXPECT_EQ(rb.size(), 16);
  EXPECT_EQ(rb.centres().centres[1], (std::vector<double>{-0.5, 0.5}));
  const Rule& r = rb.rule(rb.Flat(RuleIndex{{2, 1, 2, 1}}));
  EXPECT_EQ(r.outputs.thrust_comm_motor_rad, 2121.0);
  EXPECT_EQ(r.outputs.thrust_diff_motor_rad, -2121.5);
  ASSERT_TRUE(r.training.has_value());
  EXPECT_EQ(r.training->iterations, 17);
  EXPECT_FALSE(r.training->converged);
  EXPECT_EQ(r.training->height_error_m, 0.002);
  EXPECT_TRUE(std::isnan(r.training->velocity_error_m_s));
  EXPECT_FALSE(rb.rule(0).training.has_value());
  EXPECT_EQ(rb.rule(0).outputs.thrust_comm_motor_rad, 1111.0);
  EXPECT_EQ(rb.metadata_json(), R"({"z":1,"a":[true,null]})");  // key order kept
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string ParseError(const std::string& text) {
  return ErrorOf([&] { (void)ParseRulebaseJson(text, "rb.json"); });
}

// Found by fuzzing (fuzz/corpus/fuzz_rulebase/number-overflow.json): a number beyond a double
// was nlohmann's out_of_range, not the documented error naming the file.
TEST(FuzzyRulebaseFile, ANumberBeyondADoubleIsAnErrorNamingTheFile) {
  const std::string e = ParseError(R"({"format": "kurmet.rulebase", "version": 1e400})");
  EXPECT_TRUE(Has(e, "rb.json: not valid JSON: ")) << e;
  EXPECT_TRUE(Has(e, "1e400")) << e;
}

TEST(FuzzyRulebaseFile, MissingRuleIsNamed) {
  const std::string text = HandWritten();
  const std::size_t start = text.find(R"({"index": "2121")");
  const std::size_t end = text.find('\n', start);
  const std::string e = ParseError(text.substr(0, start) + text.substr(end + 1));
  EXPECT_TRUE(Has(e, "rb.json: ")) << e;
  EXPECT_TRUE(Has(e, "1 of 16 rule is missing: 2121")) << e;
}

TEST(FuzzyRulebaseFile, DuplicateRuleIsNamed) {
  const std::string e =
      ParseError(Replace(HandWritten(), R"("index": "2121")", R"("index": "2122")"));
  EXPECT_TRUE(Has(e, "rule 2122 appears twice")) << e;
  EXPECT_TRUE(Has(e, "missing: 2121")) << e;
}

TEST(FuzzyRulebaseFile, NullOutputIsNamed) {
  // A NaN output reaches JSON as null.
  const std::string e = ParseError(Replace(HandWritten(), R"("thrust_comm_motor_rad": 2121,)",
                                           R"("thrust_comm_motor_rad": null,)"));
  EXPECT_TRUE(Has(e, "(rule 2121): \"thrust_comm_motor_rad\" is null, not a finite number")) << e;
}

TEST(FuzzyRulebaseFile, NanTokenIsASyntaxErrorNamingTheRule) {
  const std::string e = ParseError(Replace(HandWritten(), R"("thrust_diff_motor_rad": -2121.5)",
                                           R"("thrust_diff_motor_rad": NaN)"));
  EXPECT_TRUE(Has(e, "rb.json: not valid JSON at line ")) << e;
  EXPECT_TRUE(Has(e, "(in rule 2121)")) << e;
}

TEST(FuzzyRulebaseFile, WrongVersionOrFormat) {
  std::string e = ParseError(Replace(HandWritten(), R"("version": 1)", R"("version": 2)"));
  EXPECT_TRUE(Has(e, "rb.json: \"version\" 2 is not supported")) << e;
  e = ParseError(Replace(HandWritten(), R"("kurmet.rulebase")", R"("kurmet.adaptation")"));
  EXPECT_TRUE(Has(e, "\"format\" must be \"kurmet.rulebase\"")) << e;
  e = ParseError("[1, 2]");
  EXPECT_TRUE(Has(e, "not a JSON object")) << e;
}

TEST(FuzzyRulebaseFile, UnknownKeysAreErrors) {
  std::string e =
      ParseError(Replace(HandWritten(), R"("version": 1,)", R"("version": 1, "rule": [],)"));
  EXPECT_TRUE(Has(e, "top level: unknown key \"rule\"")) << e;
  e = ParseError(Replace(HandWritten(), R"("index": "1211",)", R"("index": "1211", "comm": 3,)"));
  EXPECT_TRUE(Has(e, "(rule 1211): unknown key \"comm\"")) << e;
  e = ParseError(Replace(HandWritten(), R"("iterations": 17,)", R"("iterations": 17, "x": 1,)"));
  EXPECT_TRUE(Has(e, "(rule 2121)/training: unknown key \"x\"")) << e;
}

TEST(FuzzyRulebaseFile, RuleOffTheGridIsNamed) {
  const std::string e =
      ParseError(Replace(HandWritten(), R"("index": "2121")", R"("index": "2131")"));
  EXPECT_TRUE(Has(e, "(rule 2131): \"index\" \"2131\" is not a rule of this grid")) << e;
}

TEST(FuzzyRulebaseFile, BadCentresAreNamed) {
  const std::string e =
      ParseError(Replace(HandWritten(), R"("v_o": [-0.5, 0.5])", R"("v_o": [0.5, -0.5])"));
  EXPECT_TRUE(Has(e, "centres: v_o: centre 2 (-0.5) is not above centre 1")) << e;
}

TEST(FuzzyRulebaseFile, SeveralProblemsAreAllReported) {
  std::string text = Replace(HandWritten(), R"("thrust_comm_motor_rad": 1111,)",
                             R"("thrust_comm_motor_rad": "a",)");
  text = Replace(text, R"("converged": false)", R"("converged": 0)");
  const std::string e = ParseError(text);
  EXPECT_TRUE(Has(e, "rb.json: 2 problems:")) << e;
  EXPECT_TRUE(Has(e, "(rule 1111): \"thrust_comm_motor_rad\" is \"a\"")) << e;
  EXPECT_TRUE(Has(e, "(rule 2121)/training: \"converged\" must be true or false")) << e;
}

TEST(FuzzyRulebaseFile, NonFiniteOutputsAreNotWritten) {
  Rulebase rb{MembershipCentres{}};
  rb.mutable_rule(94).outputs.thrust_diff_motor_rad = NAN;
  EXPECT_THROW((void)RulebaseToJson(rb), std::invalid_argument);
  rb = Rulebase{MembershipCentres{}};
  rb.set_metadata_json("[1]");
  EXPECT_THROW((void)RulebaseToJson(rb), std::invalid_argument);
}

TEST(FuzzyRulebaseFile, FileRoundTripAndErrorsNameTheFile) {
  const auto dir = testing::MakeTemporaryDirectory("rulebase-file");
  const Rulebase rb = RandomRulebase(3);
  const auto path = dir / "trained.json";
  WriteRulebaseFile(path, rb);
  ExpectSameRulebase(rb, ReadRulebaseFile(path));
  EXPECT_FALSE(std::filesystem::exists(TemporaryPathFor(path)));
  std::string e = ErrorOf([&] { (void)ReadRulebaseFile(dir / "none.json"); });
  EXPECT_TRUE(Has(e, (dir / "none.json").string() + ": cannot open")) << e;
  std::ofstream(dir / "cut.json") << RulebaseToJson(rb).substr(0, 500);
  e = ErrorOf([&] { (void)ReadRulebaseFile(dir / "cut.json"); });
  EXPECT_TRUE(Has(e, (dir / "cut.json").string() + ": not valid JSON")) << e;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kurmet::control::fuzzy
