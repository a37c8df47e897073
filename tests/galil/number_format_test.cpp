// Galil numbers as text (galil/number_format.hpp): the lenient reading of replies'
// numbers (galil.md §1.4) and the writing of command arguments within the ranges the
// controller accepts (§2.3).
#include "galil/number_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace kurmet::galil {
namespace {

TEST(GalilNumber, LenientReading) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"7", 7},
      {" 14", 14},
      {"-2000", -2000},
      {"1.0000", 1},
      {" 0.5000", 0.5},
      {" .5000", 0.5},
      {"-.25", -0.25},
      {"+3", 3},
      {"5.", 5},
      {"0000000007", 7},
      {"  2.5000  ", 2.5},
      {"\t-12.1250\r\n", -12.125},
      {"2147483647.9999", 2147483647.9999},
      {"-2147483647.9999", -2147483647.9999},
  };
  for (const auto& [text, value] : cases) {
    const Result<double> parsed = ParseGalilNumber(text);
    ASSERT_TRUE(parsed.ok()) << "'" << text << "': " << parsed.problem();
    EXPECT_EQ(parsed.value(), value) << text;
  }
}

TEST(GalilNumber, RejectsWhatIsNotAGalilNumber) {
  for (const char* text :
       {"",    " ",   "-",   "+",    ".",          "-.",           "1.2.3", "1e3",
        "1E3", "inf", "nan", "0x10", "$10",        "1 2",          "1,2",   "--1",
        "+-1", "12a", "?",   ":",    "2147483648", "-2147483648.5"}) {
    const Result<double> parsed = ParseGalilNumber(text);
    EXPECT_FALSE(parsed.ok()) << "'" << text << "' read as " << parsed.value();
    if (!parsed.ok()) {
      EXPECT_NE(parsed.problem(), "");
    }
  }
  // A message quotes the text cut short and without control bytes.
  const std::string long_text = std::string(1000, 'x') + "\x01";
  const Result<double> parsed = ParseGalilNumber(long_text);
  ASSERT_FALSE(parsed.ok());
  EXPECT_LT(parsed.problem().size(), 100u) << parsed.problem();
}

TEST(GalilNumber, IntegersMustBeWhole) {
  EXPECT_EQ(ParseGalilInteger(" 1000.0000").value(), 1000);
  EXPECT_EQ(ParseGalilInteger("-2147483647").value(), -2147483647);
  EXPECT_FALSE(ParseGalilInteger("1.5").ok());
  EXPECT_NE(ParseGalilInteger("511.0001").problem().find("not a whole number"), std::string::npos);
  EXPECT_FALSE(ParseGalilInteger("x").ok());
}

TEST(GalilNumber, MultiAxisAndMultiOperandLists) {
  const std::vector<std::pair<std::string, std::vector<double>>> cases = {
      {"7, 14, 8, 20", {7, 14, 8, 20}},
      {"7,14,8,20", {7, 14, 8, 20}},
      {" 1.0000,5.0000, 2.5000 ,0.0000 ", {1, 5, 2.5, 0}},
      {" 1.0000 2.0000", {1, 2}},  // MG _TPA, _TPB
      {"200, 100, 400, 600", {200, 100, 400, 600}},
      {"-3", {-3}},
  };
  for (const auto& [text, values] : cases) {
    const auto parsed = ParseGalilNumbers(text);
    ASSERT_TRUE(parsed.ok()) << "'" << text << "': " << parsed.problem();
    EXPECT_EQ(parsed.value(), values) << text;
  }
  for (const char* text : {"", "  ", "1,,2", "1, ,2", "1,", ",1", "1, x, 3", "1;2"}) {
    EXPECT_FALSE(ParseGalilNumbers(text).ok()) << "'" << text << "'";
  }
  EXPECT_NE(ParseGalilNumbers("1, x, 3").problem().find("field 1"), std::string::npos);
}

TEST(GalilNumber, Writing) {
  EXPECT_EQ(FormatGalilNumber(12, 3), "12");
  EXPECT_EQ(FormatGalilNumber(0.125, 3), "0.125");
  EXPECT_EQ(FormatGalilNumber(-3.5, 4), "-3.5");
  EXPECT_EQ(FormatGalilNumber(0.0003, 4), "0.0003");
  EXPECT_EQ(FormatGalilNumber(9.998, 4), "9.998");
  EXPECT_EQ(FormatGalilNumber(-0.00001, 4), "0");  // no "-0"
  EXPECT_EQ(FormatGalilNumber(1.5, 0), "2");
  EXPECT_EQ(FormatGalilNumber(1023.875, 3), "1023.875");
  EXPECT_EQ(FormatGalilNumber(0.12346, 4), "0.1235");
  EXPECT_EQ(FormatGalilNumber(2147483647, 0), "2147483647");
  EXPECT_EQ(FormatGalilNumber(-2147483647.9999, 4), "-2147483647.9999");
  // What is written reads back as the value rounded to its decimals.
  for (double v = -1234.5678; v < 1234.5678; v += 0.98765) {
    for (int decimals = 0; decimals <= kMaxGalilDecimals; ++decimals) {
      const double scale = std::pow(10.0, decimals);
      const double parsed = ParseGalilNumber(FormatGalilNumber(v, decimals)).value();
      EXPECT_NEAR(parsed, std::round(v * scale) / scale, 1e-9) << v << " " << decimals;
    }
  }
}

TEST(GalilNumber, ArgumentsWithinTheControllersRanges) {
  EXPECT_EQ(FormatArgument(12, kProportionalGainArg).value(), "12");
  EXPECT_EQ(FormatArgument(1023.875, kProportionalGainArg).value(), "1023.875");
  EXPECT_EQ(FormatArgument(0.0003, kTorqueLimitArg).value(), "0.0003");
  EXPECT_EQ(FormatArgument(-32767, kContourIncrementArg).value(), "-32767");
  EXPECT_EQ(FormatArgument(500, kSampleTimeArg).value(), "500");
  EXPECT_EQ(FormatArgument(531.25, kSampleTimeArg).value(), "531.25");

  const auto too_big = FormatArgument(2000, kProportionalGainArg);
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.problem(), "KP: 2000 is outside the allowed range [0, 1023.875]");
  EXPECT_EQ(FormatArgument(-0.5, kDerivativeGainArg).problem(),
            "KD: -0.5 is outside the allowed range [0, 4095.875]");
  EXPECT_EQ(FormatArgument(10, kTorqueLimitArg).problem(),
            "TL: 10 is outside the allowed range [0, 9.998]");
  EXPECT_EQ(FormatArgument(0, kErrorLimitArg).problem(),
            "ER: 0 is outside the allowed range [1, 2147483647]");
  EXPECT_EQ(FormatArgument(32768, kContourIncrementArg).problem(),
            "CD: 32768 is outside the allowed range [-32767, 32767]");
  EXPECT_EQ(FormatArgument(9, kContourTimeArg).problem(),
            "DT: 9 is outside the allowed range [1, 8]");
  EXPECT_EQ(FormatArgument(3, kContourTimeArg).value(), "3");
  EXPECT_EQ(FormatArgument(16384, kErrorLimitArg).value(), "16384");
  EXPECT_EQ(FormatArgument(9.99, kPeakTorqueLimitArg).value(), "9.99");
  EXPECT_EQ(FormatArgument(9.998, kPeakTorqueLimitArg).problem(),
            "TK: 9.998 is outside the allowed range [0, 9.99]");
  for (double v :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e300}) {
    const auto r = FormatArgument(v, kContourIncrementArg);
    ASSERT_FALSE(r.ok()) << v;
    EXPECT_EQ(r.problem().rfind("CD: ", 0), 0u) << r.problem();
  }
}

// An argument the controller takes as an integer refuses a fraction rather than rounding it
// (DT 1.4 is not DT 1), however small the fraction.
TEST(GalilNumber, IntegerArgumentsRefuseFractions) {
  EXPECT_EQ(FormatArgument(1.4, kContourTimeArg).problem(),
            "DT: 1.4 is not an integer, allowed range [1, 8]");
  EXPECT_EQ(FormatArgument(7.5, kContourTimeArg).problem(),
            "DT: 7.5 is not an integer, allowed range [1, 8]");
  EXPECT_EQ(FormatArgument(1.000000000001, kContourTimeArg).problem(),
            "DT: 1.000000000001 is not an integer, allowed range [1, 8]");
  EXPECT_EQ(FormatArgument(100.5, kErrorLimitArg).problem(),
            "ER: 100.5 is not an integer, allowed range [1, 2147483647]");
  EXPECT_EQ(FormatArgument(0.5, kOffOnErrorArg).problem(),
            "OE: 0.5 is not an integer, allowed range [0, 3]");
  EXPECT_EQ(
      FormatAxisCommand(kContourIncrementArg, std::vector<double>{10, 2.5, -30, 40}).problem(),
      "CD axis B: 2.5 is not an integer, allowed range [-32767, 32767]");
  // Arguments with decimals keep taking fractions.
  EXPECT_EQ(FormatArgument(1.4, kTorqueLimitArg).value(), "1.4");
}

TEST(GalilNumber, AxisCommands) {
  EXPECT_EQ(FormatAxisCommand(kProportionalGainArg, std::vector<double>{12, 14, 16, 20}).value(),
            "KP 12,14,16,20");
  EXPECT_EQ(FormatAxisCommand(kContourIncrementArg, std::vector<double>{10, 20, -30, 40}).value(),
            "CD 10,20,-30,40");
  EXPECT_EQ(FormatAxisCommand(kTorqueLimitArg, std::vector<double>{1, 5, 9.998, 0.5}).value(),
            "TL 1,5,9.998,0.5");
  const auto bad = FormatAxisCommand(kProportionalGainArg, std::vector<double>{12, 14, 2000, 20});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.problem(), "KP axis C: 2000 is outside the allowed range [0, 1023.875]");
}

}  // namespace
}  // namespace kurmet::galil
