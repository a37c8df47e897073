// The rulebase of the fuzzy controller and its inference (Sec. 3.4, Eq. 3.1-3.4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "control/fuzzy/rulebase.hpp"

namespace kurmet::control::fuzzy {
namespace {

// Sums and products of up to 16 terms of order 100 rad: round-off well below this.
constexpr double kInferenceTol = 1e-12;

RuleIndex R(int h, int v, int dh, int dv) {
  return RuleIndex{{h, v, dh, dv}};
}

TEST(FuzzyRulebase, ShapeOfTableThreeThree) {
  const Rulebase rb{MembershipCentres{}};
  EXPECT_EQ(rb.size(), 189);  // 3 * 7 * 3 * 3
  EXPECT_EQ(rb.CentreRule(), R(2, 4, 2, 2));
  EXPECT_EQ(ToString(rb.CentreRule()), "2422");
  const FuzzyInputs c = rb.RuleCentre(R(2, 4, 2, 2));
  EXPECT_EQ(c.height_m, 0.58);
  EXPECT_EQ(c.velocity_m_s, 0.0);
  EXPECT_EQ(c.delta_height_m, 0.0);
  EXPECT_EQ(c.delta_velocity_m_s, 0.0);
  const FuzzyInputs corner = rb.RuleCentre(R(3, 1, 1, 3));
  EXPECT_EQ(corner.height_m, 0.62);
  EXPECT_EQ(corner.velocity_m_s, -0.6);
  EXPECT_EQ(corner.delta_height_m, -0.02);
  EXPECT_EQ(corner.delta_velocity_m_s, 0.2);
  for (int flat = 0; flat < rb.size(); ++flat) {
    EXPECT_FALSE(rb.rule(flat).training.has_value());
    EXPECT_EQ(rb.rule(flat).outputs, FuzzyOutputs{});
  }
}

// h_o slowest, dv_d fastest: flat = 63 (h - 1) + 9 (v - 1) + 3 (dh - 1) + (dv - 1).
TEST(FuzzyRulebase, FlatOrder) {
  const Rulebase rb{MembershipCentres{}};
  EXPECT_EQ(rb.Flat(R(1, 1, 1, 1)), 0);
  EXPECT_EQ(rb.Flat(R(1, 1, 1, 2)), 1);
  EXPECT_EQ(rb.Flat(R(1, 1, 2, 1)), 3);
  EXPECT_EQ(rb.Flat(R(1, 2, 1, 1)), 9);
  EXPECT_EQ(rb.Flat(R(2, 1, 1, 1)), 63);
  EXPECT_EQ(rb.Flat(R(2, 4, 2, 2)), 94);
  EXPECT_EQ(rb.Flat(R(3, 7, 3, 3)), 188);
  EXPECT_EQ(rb.Index(94), R(2, 4, 2, 2));
  for (int flat = 0; flat < rb.size(); ++flat) EXPECT_EQ(rb.Flat(rb.Index(flat)), flat);
  EXPECT_THROW(rb.Flat(R(2, 8, 2, 2)), std::out_of_range);
  EXPECT_THROW(rb.Flat(R(0, 4, 2, 2)), std::out_of_range);
  EXPECT_THROW(rb.Index(189), std::out_of_range);
  EXPECT_THROW(rb.rule(-1), std::out_of_range);
}

TEST(FuzzyRulebase, ParseRuleIndex) {
  const MembershipCentres m;
  EXPECT_EQ(ParseRuleIndex("2422", m), R(2, 4, 2, 2));
  EXPECT_EQ(ParseRuleIndex("3733", m), R(3, 7, 3, 3));
  for (const char* bad : {"", "242", "24222", "2822", "0422", "4422", "2a22", " 422", "2-22"}) {
    EXPECT_FALSE(ParseRuleIndex(bad, m).has_value()) << bad;
  }
}

// Sec. 3.5: adjacent rules differ in one digit by 1 (2422 and 2421 are adjacent).
TEST(FuzzyRulebase, NeighboursOfTheCentreRule) {
  const Rulebase rb{MembershipCentres{}};
  std::vector<std::string> names;
  for (const RuleIndex& n : rb.Neighbours(R(2, 4, 2, 2))) names.push_back(ToString(n));
  EXPECT_EQ(names, (std::vector<std::string>{"1422", "3422", "2322", "2522", "2412", "2432", "2421",
                                             "2423"}));
}

TEST(FuzzyRulebase, NeighboursOfCorners) {
  const Rulebase rb{MembershipCentres{}};
  std::vector<std::string> low, high;
  for (const RuleIndex& n : rb.Neighbours(R(1, 1, 1, 1))) low.push_back(ToString(n));
  for (const RuleIndex& n : rb.Neighbours(R(3, 7, 3, 3))) high.push_back(ToString(n));
  EXPECT_EQ(low, (std::vector<std::string>{"2111", "1211", "1121", "1112"}));
  EXPECT_EQ(high, (std::vector<std::string>{"2733", "3633", "3723", "3732"}));
}

TEST(FuzzyRulebase, InvalidCentresAreRejectedWithTheProblem) {
  MembershipCentres m;
  m.centres[1] = {0.2, 0.0};
  try {
    const Rulebase rb(m);
    FAIL() << "accepted decreasing centres";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v_o: centre 2"), std::string::npos) << e.what();
  }
}

// Eq. 3.1-3.2 with rule 2422's outputs (Sec. 3.4): 61.8 + 7.4 and 61.8 - 7.4.
TEST(FuzzyRulebase, ThrustAngles) {
  const ThrustAngles t = ToThrustAngles({61.8, 7.4});
  EXPECT_NEAR(t.thigh_motor_rad, 69.2, kInferenceTol);
  EXPECT_NEAR(t.shank_motor_rad, 54.4, kInferenceTol);
}

TEST(FuzzyInference, AtARuleCentreOnlyThatRule) {
  Rulebase rb{MembershipCentres{}};
  for (int flat = 0; flat < rb.size(); ++flat) {
    rb.mutable_rule(flat).outputs = {60.0 + flat, -flat / 10.0};
  }
  for (const int flat : {0, 94, 100, 188}) {
    const Inference inf = Infer(rb, rb.RuleCentre(rb.Index(flat)));
    ASSERT_EQ(inf.active.size(), 1u);
    EXPECT_EQ(inf.active[0].flat, flat);
    EXPECT_EQ(inf.active[0].certainty, 1.0);
    EXPECT_EQ(inf.outputs, rb.rule(flat).outputs);
  }
}

// Rule 2422 alone at (61.8, 7.4), the rest zero; v_o = 0.1 gives mu_2422 = mu_2522 = 0.5.
TEST(FuzzyInference, ThesisExample) {
  Rulebase rb{MembershipCentres{}};
  rb.mutable_rule(rb.Flat(R(2, 4, 2, 2))).outputs = {61.8, 7.4};
  const Inference inf = Infer(rb, {0.58, 0.1, 0.0, 0.0});
  ASSERT_EQ(inf.active.size(), 2u);
  EXPECT_EQ(inf.active[0].flat, rb.Flat(R(2, 4, 2, 2)));
  EXPECT_EQ(inf.active[1].flat, rb.Flat(R(2, 5, 2, 2)));
  EXPECT_NEAR(inf.active[0].certainty, 0.5, kInferenceTol);
  EXPECT_NEAR(inf.active[1].certainty, 0.5, kInferenceTol);
  EXPECT_NEAR(inf.outputs.thrust_comm_motor_rad, 30.9, kInferenceTol);
  EXPECT_NEAR(inf.outputs.thrust_diff_motor_rad, 3.7, kInferenceTol);
}

// h_o = 0.55: mu_0.54 = 0.75, mu_0.58 = 0.25; v_o = 0.1: mu_0.0 = mu_0.2 = 0.5. Eq. 3.3 by
// hand: 1422 and 1522 0.375 each, 2422 and 2522 0.125 each.
TEST(FuzzyInference, ProductOfCertaintiesByHand) {
  Rulebase rb{MembershipCentres{}};
  rb.mutable_rule(rb.Flat(R(1, 4, 2, 2))).outputs = {10, 1};
  rb.mutable_rule(rb.Flat(R(1, 5, 2, 2))).outputs = {20, 2};
  rb.mutable_rule(rb.Flat(R(2, 4, 2, 2))).outputs = {30, 3};
  rb.mutable_rule(rb.Flat(R(2, 5, 2, 2))).outputs = {40, 4};
  const Inference inf = Infer(rb, {0.55, 0.1, 0.0, 0.0});
  ASSERT_EQ(inf.active.size(), 4u);
  const double expected[] = {0.375, 0.375, 0.125, 0.125};
  const RuleIndex rules[] = {R(1, 4, 2, 2), R(1, 5, 2, 2), R(2, 4, 2, 2), R(2, 5, 2, 2)};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(inf.active[k].flat, rb.Flat(rules[k]));
    EXPECT_NEAR(inf.active[k].certainty, expected[k], kInferenceTol);
  }
  // Eq. 3.4: 0.375 * 10 + 0.375 * 20 + 0.125 * 30 + 0.125 * 40 = 20.
  EXPECT_NEAR(inf.outputs.thrust_comm_motor_rad, 20.0, kInferenceTol);
  EXPECT_NEAR(inf.outputs.thrust_diff_motor_rad, 2.0, kInferenceTol);
}

FuzzyInputs RandomInputs(std::mt19937_64& rng, double margin) {
  const MembershipCentres m;
  std::array<double, kNumInputs> x{};
  for (int i = 0; i < kNumInputs; ++i) {
    const double lo = m.centres[i].front(), hi = m.centres[i].back(), span = hi - lo;
    x[i] = std::uniform_real_distribution<double>(lo - margin * span, hi + margin * span)(rng);
  }
  return FromArray(x);
}

TEST(FuzzyInference, AtMostSixteenRulesWithCertaintiesSummingToOne) {
  Rulebase rb{MembershipCentres{}};
  std::mt19937_64 rng(20240611);
  for (int flat = 0; flat < rb.size(); ++flat) {
    rb.mutable_rule(flat).outputs = {std::uniform_real_distribution<double>(40, 80)(rng),
                                     std::uniform_real_distribution<double>(-10, 10)(rng)};
  }
  int sixteen = 0;
  for (int n = 0; n < 100000; ++n) {
    const Inference inf = Infer(rb, RandomInputs(rng, 0.2));
    ASSERT_GE(inf.active.size(), 1u);
    ASSERT_LE(inf.active.size(), 16u);
    sixteen += inf.active.size() == 16;
    double sum = 0;
    for (std::size_t k = 0; k < inf.active.size(); ++k) {
      ASSERT_GT(inf.active[k].certainty, 0.0);
      if (k) {
        ASSERT_LT(inf.active[k - 1].flat, inf.active[k].flat);
      }
      sum += inf.active[k].certainty;
    }
    ASSERT_NEAR(sum, 1.0, kInferenceTol);
  }
  // Inside the grid on all four inputs (0.4^... of the samples) all 16 fire.
  EXPECT_GT(sixteen, 10000);
}

// Multilinear interpolation reproduces a function linear in the inputs exactly inside the
// grid: with u_z = a + b . centre(z), y(x) = a + b . x. Outside, the saturated inputs count
// as the outermost centre.
TEST(FuzzyInference, ReproducesALinearFunctionOfTheCentres) {
  Rulebase rb{MembershipCentres{}};
  const std::array<double, kNumInputs> b_comm = {100.0, 12.0, 250.0, -30.0};
  const std::array<double, kNumInputs> b_diff = {-5.0, -9.0, 3.0, 20.0};
  const auto linear = [&](const std::array<double, kNumInputs>& x, double a,
                          const std::array<double, kNumInputs>& b) {
    double y = a;
    for (int i = 0; i < kNumInputs; ++i) y += b[i] * x[i];
    return y;
  };
  for (int flat = 0; flat < rb.size(); ++flat) {
    const auto c = AsArray(rb.RuleCentre(rb.Index(flat)));
    rb.mutable_rule(flat).outputs = {linear(c, 2.0, b_comm), linear(c, 7.0, b_diff)};
  }
  std::mt19937_64 rng(7);
  const MembershipCentres m;
  for (int n = 0; n < 20000; ++n) {
    const FuzzyInputs in = RandomInputs(rng, 0.3);
    auto x = AsArray(in);
    for (int i = 0; i < kNumInputs; ++i) {
      x[i] = std::clamp(x[i], m.centres[i].front(), m.centres[i].back());
    }
    const Inference inf = Infer(rb, in);
    ASSERT_NEAR(inf.outputs.thrust_comm_motor_rad, linear(x, 2.0, b_comm), kInferenceTol);
    ASSERT_NEAR(inf.outputs.thrust_diff_motor_rad, linear(x, 7.0, b_diff), kInferenceTol);
  }
}

TEST(FuzzyInference, NanInputGivesNanAndNoRule) {
  Rulebase rb{MembershipCentres{}};
  const Inference inf = Infer(rb, {0.58, std::nan(""), 0.0, 0.0});
  EXPECT_TRUE(std::isnan(inf.outputs.thrust_comm_motor_rad));
  EXPECT_TRUE(std::isnan(inf.outputs.thrust_diff_motor_rad));
  EXPECT_TRUE(inf.active.empty());
}

}  // namespace
}  // namespace kurmet::control::fuzzy
