// On-line adaptation (Sec. 3.6, Eq. 3.5-3.8) and its file: backup, atomic write, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/atomic_file.hpp"
#include "tests/control/fuzzy_test_support.hpp"

namespace kurmet::control::fuzzy {
namespace {

using testing::ErrorOf;
using testing::Has;

constexpr double kAdaptationTol = 1e-15;

// Two active rules as at v_o = 0.1 (mu = 0.5 each), then 0.3 / 0.7. By hand, with K1 = 20
// rad/m, K2 = 2 rad/(m/s):
//   hop 1: e_h = 0.01, e_v = -0.05 -> comm += 20 * 0.5 * 0.01 = 0.1, diff -= 2 * 0.5 * -0.05
//          = +0.05 for both rules;
//   hop 2: e_h = -0.02, e_v = 0.1 -> rule A: comm += 20 * 0.3 * -0.02 = -0.12,
//          diff -= 2 * 0.3 * 0.1 = -0.06; rule B: comm += -0.28, diff -= 0.14.
TEST(FuzzyAdaptation, EquationsThreeSevenAndEightByHand) {
  Adaptation a{MembershipCentres{}};
  const int rule_a = 94, rule_b = 103;  // 2422 and 2522
  const AdaptationGains gains{20.0, 2.0};
  ASSERT_TRUE(a.Update({{rule_a, 0.5}, {rule_b, 0.5}}, 0.01, -0.05, gains));
  EXPECT_NEAR(a.offset(rule_a).thrust_comm_motor_rad, 0.1, kAdaptationTol);
  EXPECT_NEAR(a.offset(rule_a).thrust_diff_motor_rad, 0.05, kAdaptationTol);
  EXPECT_NEAR(a.offset(rule_b).thrust_comm_motor_rad, 0.1, kAdaptationTol);
  EXPECT_NEAR(a.offset(rule_b).thrust_diff_motor_rad, 0.05, kAdaptationTol);
  ASSERT_TRUE(a.Update({{rule_a, 0.3}, {rule_b, 0.7}}, -0.02, 0.1, gains));
  EXPECT_NEAR(a.offset(rule_a).thrust_comm_motor_rad, 0.1 - 0.12, kAdaptationTol);
  EXPECT_NEAR(a.offset(rule_a).thrust_diff_motor_rad, 0.05 - 0.06, kAdaptationTol);
  EXPECT_NEAR(a.offset(rule_b).thrust_comm_motor_rad, 0.1 - 0.28, kAdaptationTol);
  EXPECT_NEAR(a.offset(rule_b).thrust_diff_motor_rad, 0.05 - 0.14, kAdaptationTol);
  EXPECT_EQ(a.updates(rule_a), 2);
  EXPECT_EQ(a.updates(rule_b), 2);
  EXPECT_EQ(a.adapted_rules(), 2);
  for (int flat = 0; flat < a.size(); ++flat) {
    if (flat == rule_a || flat == rule_b) continue;
    EXPECT_EQ(a.offset(flat), FuzzyOutputs{});
    EXPECT_EQ(a.updates(flat), 0);
  }
}

// Normalised: certainties 0.3 / 0.7, sum of squares 0.58. By hand, K1 = 20 rad/m,
// K2 = 2 rad/(m/s), e_h = -0.02, e_v = 0.1: rule A comm += 20 * 0.3 / 0.58 * -0.02 =
// -0.20689655, diff -= 2 * 0.3 / 0.58 * 0.1 = -0.10344828; rule B -0.48275862 and
// -0.24137931. The inferred output (certainty-weighted) then moves by 0.3 * A + 0.7 * B =
// K1 e_h = -0.4 and -K2 e_v = -0.2, where Eq. 3.7-3.8 as printed move it by 0.58 of that.
TEST(FuzzyAdaptation, NormalisedUpdatesMoveTheOutputByTheGainTimesTheErrorByHand) {
  Adaptation a{MembershipCentres{}};
  const int rule_a = 94, rule_b = 103;
  ASSERT_TRUE(a.Update({{rule_a, 0.3}, {rule_b, 0.7}}, -0.02, 0.1, {20.0, 2.0, true}));
  EXPECT_NEAR(a.offset(rule_a).thrust_comm_motor_rad, -0.20689655172413793, 1e-15);
  EXPECT_NEAR(a.offset(rule_a).thrust_diff_motor_rad, -0.10344827586206896, 1e-15);
  EXPECT_NEAR(a.offset(rule_b).thrust_comm_motor_rad, -0.48275862068965517, 1e-15);
  EXPECT_NEAR(a.offset(rule_b).thrust_diff_motor_rad, -0.24137931034482757, 1e-15);
  const auto output_change = [&](auto member) {
    return 0.3 * (a.offset(rule_a).*member) + 0.7 * (a.offset(rule_b).*member);
  };
  EXPECT_NEAR(output_change(&FuzzyOutputs::thrust_comm_motor_rad), -0.4, 1e-15);
  EXPECT_NEAR(output_change(&FuzzyOutputs::thrust_diff_motor_rad), -0.2, 1e-15);
  Adaptation printed{MembershipCentres{}};
  ASSERT_TRUE(printed.Update({{rule_a, 0.3}, {rule_b, 0.7}}, -0.02, 0.1, {20.0, 2.0, false}));
  EXPECT_NEAR(0.3 * printed.offset(rule_a).thrust_comm_motor_rad +
                  0.7 * printed.offset(rule_b).thrust_comm_motor_rad,
              -0.4 * 0.58, 1e-15);
}

// Shared parts: four active rules across two v_o cells, 2422 (0.2), 2522 (0.3), 3422 (0.1) and
// 3522 (0.4). The v_o = 0 cell (second digit 4) has certainty 0.2 + 0.1 = 0.3, the v_o = 0.2
// cell (digit 5) 0.3 + 0.4 = 0.7; the sums of squares are 0.3^2 + 0.7^2 = 0.58 over the cells
// and 0.04 + 0.09 + 0.01 + 0.16 = 0.30 over the rules. By hand, K1 = 20 rad/m, K2 = 2
// rad/(m/s), normalised, 0.75 of the comm update and 0.5 of the diff update shared,
// e_h = 0.01 m, e_v = -0.05 m/s:
//   every rule of the v_o = 0 cell:   comm += 20 * 0.75 * 0.3 / 0.58 * 0.01,
//                                     diff -= 2 * 0.5 * 0.3 / 0.58 * -0.05;
//   every rule of the v_o = 0.2 cell: the same with 0.7 for 0.3;
//   each active rule besides:         comm += 20 * 0.25 * mu / 0.30 * 0.01,
//                                     diff -= 2 * 0.5 * mu / 0.30 * -0.05.
// The inferred output at the hop moves by 0.75 K1 e_h + 0.25 K1 e_h = 0.2 rad and by
// -K2 e_v = 0.1 rad, as without sharing; the other five v_o cells do not move.
TEST(FuzzyAdaptation, SharedPartsMoveEveryRuleOfTheHopsVelocityCellsByHand) {
  const MembershipCentres centres;
  const Rulebase shape(centres);
  const auto flat = [&](const char* index) { return shape.Flat(*ParseRuleIndex(index, centres)); };
  Adaptation a{centres};
  const std::vector<ActiveRule> active = {
      {flat("2422"), 0.2}, {flat("2522"), 0.3}, {flat("3422"), 0.1}, {flat("3522"), 0.4}};
  AdaptationGains gains{20.0, 2.0, true};
  gains.height_shared_fraction = 0.75;
  gains.velocity_shared_fraction = 0.5;
  ASSERT_TRUE(a.Update(active, 0.01, -0.05, gains));

  const double comm_cell_0 = 20 * 0.75 * 0.3 / 0.58 * 0.01;
  const double comm_cell_2 = 20 * 0.75 * 0.7 / 0.58 * 0.01;
  const double diff_cell_0 = -2 * 0.5 * 0.3 / 0.58 * -0.05;
  const double diff_cell_2 = -2 * 0.5 * 0.7 / 0.58 * -0.05;
  const auto comm_own = [](double mu) { return 20 * 0.25 * mu / 0.30 * 0.01; };
  const auto diff_own = [](double mu) { return -2 * 0.5 * mu / 0.30 * -0.05; };
  const struct {
    const char* rule;
    double comm, diff;
  } expected[] = {
      {"2422", comm_cell_0 + comm_own(0.2), diff_cell_0 + diff_own(0.2)},
      {"2522", comm_cell_2 + comm_own(0.3), diff_cell_2 + diff_own(0.3)},
      {"3422", comm_cell_0 + comm_own(0.1), diff_cell_0 + diff_own(0.1)},
      {"3522", comm_cell_2 + comm_own(0.4), diff_cell_2 + diff_own(0.4)},
      {"1411", comm_cell_0, diff_cell_0},  // inactive rules of the two cells
      {"3433", comm_cell_0, diff_cell_0},
      {"1513", comm_cell_2, diff_cell_2},
      {"2531", comm_cell_2, diff_cell_2},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.rule);
    EXPECT_NEAR(a.offset(flat(e.rule)).thrust_comm_motor_rad, e.comm, kAdaptationTol);
    EXPECT_NEAR(a.offset(flat(e.rule)).thrust_diff_motor_rad, e.diff, kAdaptationTol);
    EXPECT_EQ(a.updates(flat(e.rule)), 1);
  }
  for (const char* untouched : {"2322", "2622", "1111", "3733"}) {
    EXPECT_EQ(a.offset(flat(untouched)), FuzzyOutputs{}) << untouched;
    EXPECT_EQ(a.updates(flat(untouched)), 0) << untouched;
  }
  EXPECT_EQ(a.adapted_rules(), 2 * 3 * 3 * 3);  // two v_o cells of 27 rules

  double comm_change = 0, diff_change = 0;
  for (const ActiveRule& r : active) {
    comm_change += r.certainty * a.offset(r.flat).thrust_comm_motor_rad;
    diff_change += r.certainty * a.offset(r.flat).thrust_diff_motor_rad;
  }
  EXPECT_NEAR(comm_change, 20 * 0.01, 1e-15);
  EXPECT_NEAR(diff_change, -2 * -0.05, 1e-15);
}

TEST(FuzzyAdaptation, LostMeasurementChangesNothing) {
  Adaptation a{MembershipCentres{}};
  EXPECT_FALSE(a.Update({{94, 1.0}}, NAN, 0.0, {20, 2}));
  EXPECT_FALSE(a.Update({{94, 1.0}}, 0.0, INFINITY, {20, 2}));
  EXPECT_EQ(a.adapted_rules(), 0);
  EXPECT_THROW(a.Update({{189, 1.0}}, 0.0, 0.0, {20, 2}), std::out_of_range);
}

TEST(FuzzyAdaptation, GainsAreChecked) {
  EXPECT_TRUE(CheckGains({20, 2}).empty());
  EXPECT_EQ(CheckGains({-1, 2}).size(), 1u);
  EXPECT_EQ(CheckGains({1, NAN}).size(), 1u);
  for (double fraction : {-0.1, 1.5, double(NAN)}) {
    AdaptationGains g{20, 2, true};
    g.height_shared_fraction = fraction;
    ASSERT_EQ(CheckGains(g).size(), 1u) << fraction;
    EXPECT_TRUE(Has(CheckGains(g)[0], "height_shared_fraction must be in [0, 1]"));
    g.height_shared_fraction = 0;
    g.velocity_shared_fraction = fraction;
    ASSERT_EQ(CheckGains(g).size(), 1u) << fraction;
    EXPECT_TRUE(Has(CheckGains(g)[0], "velocity_shared_fraction must be in [0, 1]"));
  }
}

TEST(FuzzyAdaptation, ApplyAddsTheOffsets) {
  Rulebase trained = testing::RandomRulebase(2);
  Adaptation a{MembershipCentres{}};
  a.Set(94, {0.25, -0.5}, 3);
  const Rulebase adapted = a.Apply(trained);
  EXPECT_EQ(adapted.rule(94).outputs.thrust_comm_motor_rad,
            trained.rule(94).outputs.thrust_comm_motor_rad + 0.25);
  EXPECT_EQ(adapted.rule(94).outputs.thrust_diff_motor_rad,
            trained.rule(94).outputs.thrust_diff_motor_rad - 0.5);
  EXPECT_EQ(adapted.rule(93).outputs, trained.rule(93).outputs);
  EXPECT_EQ(adapted.metadata_json(), trained.metadata_json());
  MembershipCentres other;
  other.centres[0] = {0.5, 0.6};
  EXPECT_THROW((void)Adaptation(other).Apply(trained), std::invalid_argument);
}

TEST(FuzzyAdaptationFile, RoundTripListsOnlyAdaptedRules) {
  Adaptation a{MembershipCentres{}};
  a.Set(94, {0.1 + 0.2, -1.0 / 3.0}, 5);
  a.Set(0, {1e-17, 0}, 1);
  const std::string text = AdaptationToJson(a);
  EXPECT_TRUE(Has(text, R"({"index": "2422", "thrust_comm_offset_motor_rad": 0.30000000000000004, )"
                        R"("thrust_diff_offset_motor_rad": -0.3333333333333333, "updates": 5})"))
      << text;
  EXPECT_TRUE(Has(text, R"("index": "1111")"));
  EXPECT_FALSE(Has(text, R"("index": "1112")"));
  const Adaptation back = ParseAdaptationJson(text, "a.json");
  for (int flat = 0; flat < a.size(); ++flat) {
    EXPECT_EQ(back.offset(flat), a.offset(flat));
    EXPECT_EQ(back.updates(flat), a.updates(flat));
  }
  EXPECT_EQ(AdaptationToJson(Adaptation{MembershipCentres{}}).find("\"index\""), std::string::npos);
}

TEST(FuzzyAdaptationFile, ParseErrorsNameTheRule) {
  Adaptation a{MembershipCentres{}};
  a.Set(94, {0.5, 0.25}, 2);
  const std::string text = AdaptationToJson(a);
  const auto error = [](const std::string& t) {
    return ErrorOf([&] { (void)ParseAdaptationJson(t, "a.json"); });
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  std::string e = error(replaced(R"("updates": 2)", R"("updates": 0)"));
  EXPECT_TRUE(Has(e, "a.json: /rules/0 (rule 2422): \"updates\" must be an integer >= 1")) << e;
  e = error(replaced(R"("thrust_diff_offset_motor_rad": 0.25)",
                     R"("thrust_diff_offset_motor_rad": null)"));
  EXPECT_TRUE(Has(e, "(rule 2422): \"thrust_diff_offset_motor_rad\" is null")) << e;
  e = error(replaced(R"("version": 1)", R"("version": 3)"));
  EXPECT_TRUE(Has(e, "a.json: \"version\" 3 is not supported")) << e;
  const std::size_t start = text.find("    {\"index\"");
  const std::size_t end = text.find('}', start);
  const std::string rule = text.substr(start, end - start + 1);
  e = error(replaced(rule, rule + ",\n" + rule));
  EXPECT_TRUE(Has(e, "/rules/1 (rule 2422): rule 2422 appears twice")) << e;
}

TEST(FuzzyAdaptationFile, MissingFileIsEmptyCorruptFileIsAnError) {
  const auto dir = testing::MakeTemporaryDirectory("adaptation");
  const MembershipCentres centres;
  EXPECT_EQ(ReadAdaptationFile(dir / "none.json", centres).adapted_rules(), 0);
  std::ofstream(dir / "corrupt.json") << "{\"format\": \"kurmet.adaptation\", \"vers";
  std::string e = ErrorOf([&] { (void)ReadAdaptationFile(dir / "corrupt.json", centres); });
  EXPECT_TRUE(Has(e, (dir / "corrupt.json").string() + ": not valid JSON")) << e;
  std::ofstream(dir / "empty.json");
  e = ErrorOf([&] { (void)ReadAdaptationFile(dir / "empty.json", centres); });
  EXPECT_TRUE(Has(e, (dir / "empty.json").string() + ": not valid JSON")) << e;
  MembershipCentres other = centres;
  other.centres[3] = {-0.3, 0.0, 0.3};
  WriteAdaptationFile(dir / "other.json", Adaptation(other));
  e = ErrorOf([&] { (void)ReadAdaptationFile(dir / "other.json", centres); });
  EXPECT_TRUE(Has(e, (dir / "other.json").string() + ": its membership centres differ")) << e;
  std::filesystem::create_directory(dir / "a_directory.json");
  e = ErrorOf([&] { (void)ReadAdaptationFile(dir / "a_directory.json", centres); });
  EXPECT_TRUE(Has(e, "a_directory.json: is a directory")) << e;
  std::filesystem::remove_all(dir);
}

TEST(FuzzyAdaptationFile, EachWriteBacksUpThePreviousFile) {
  const auto dir = testing::MakeTemporaryDirectory("adaptation-backup");
  const auto path = dir / "adaptation.json";
  const MembershipCentres centres;
  Adaptation first{centres}, second{centres};
  first.Set(94, {0.5, 0.25}, 1);
  second.Set(95, {-0.5, 0.75}, 2);
  WriteAdaptationFile(path, first);
  EXPECT_FALSE(std::filesystem::exists(AdaptationBackupPath(path)));  // nothing to back up
  WriteAdaptationFile(path, second);
  EXPECT_EQ(ReadWholeFile(path), AdaptationToJson(second));
  EXPECT_EQ(ReadWholeFile(AdaptationBackupPath(path)), AdaptationToJson(first));
  EXPECT_EQ(AdaptationBackupPath(path).string(), path.string() + ".bak");
  EXPECT_FALSE(std::filesystem::exists(TemporaryPathFor(path)));
  EXPECT_EQ(ReadAdaptationFile(path, centres).updates(95), 2);
  std::filesystem::remove_all(dir);
}

// A write that fails after the backup (here: a directory where the temporary file goes, which
// fails even for root) leaves the old file as it was.
TEST(FuzzyAdaptationFile, FailedWriteLeavesTheOldFileIntact) {
  const auto dir = testing::MakeTemporaryDirectory("adaptation-crash");
  const auto path = dir / "adaptation.json";
  const MembershipCentres centres;
  Adaptation old{centres}, next{centres};
  old.Set(94, {0.5, 0.25}, 1);
  next.Set(94, {9.0, 9.0}, 7);
  WriteAdaptationFile(path, old);
  std::filesystem::create_directory(TemporaryPathFor(path));
  const std::string e = ErrorOf([&] { WriteAdaptationFile(path, next); });
  EXPECT_TRUE(Has(e, TemporaryPathFor(path).string() + ": cannot create the temporary file")) << e;
  EXPECT_EQ(ReadWholeFile(path), AdaptationToJson(old));
  EXPECT_EQ(ReadAdaptationFile(path, centres).offset(94), (FuzzyOutputs{0.5, 0.25}));
  EXPECT_EQ(ReadWholeFile(AdaptationBackupPath(path)), AdaptationToJson(old));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kurmet::control::fuzzy
