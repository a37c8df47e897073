// The input membership functions of the fuzzy controller (Sec. 3.4, Fig. 3.10, Table 3.3).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/fuzzy/membership.hpp"

namespace kurmet::control::fuzzy {
namespace {

const std::vector<double> kVelocityCentres = {-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6};

// Round-off of one subtraction and one division of numbers of order 1.
constexpr double kMembershipTol = 1e-15;

TEST(FuzzyMembership, TableThreeThreeIsTheDefault) {
  const MembershipCentres m;
  EXPECT_EQ(m.centres[0], (std::vector<double>{0.54, 0.58, 0.62}));
  EXPECT_EQ(m.centres[1], kVelocityCentres);
  EXPECT_EQ(m.centres[2], (std::vector<double>{-0.02, 0.0, 0.02}));
  EXPECT_EQ(m.centres[3], (std::vector<double>{-0.2, 0.0, 0.2}));
  EXPECT_TRUE(CheckCentres(m).empty());
  EXPECT_STREQ(InputName(0), "h_o");
  EXPECT_STREQ(InputName(1), "v_o");
  EXPECT_STREQ(InputName(2), "dh_d");
  EXPECT_STREQ(InputName(3), "dv_d");
}

// Sec. 3.4: "if the current hop velocity v_o is 0.1 m/s, then mu_0.0 = mu_0.2 = 0.5".
TEST(FuzzyMembership, ThesisExampleHalfwayBetweenTwoCentres) {
  const Membership m = Fuzzify(kVelocityCentres, 0.1);
  EXPECT_EQ(m.lower, 3);  // the function centred at 0.0
  EXPECT_NEAR(m.lower_certainty, 0.5, kMembershipTol);
}

// By hand: 0.25 lies a quarter of the way from 0.2 to 0.4, so mu_0.2 = 0.75, mu_0.4 = 0.25.
TEST(FuzzyMembership, LinearBetweenCentres) {
  const Membership m = Fuzzify(kVelocityCentres, 0.25);
  EXPECT_EQ(m.lower, 4);
  EXPECT_NEAR(m.lower_certainty, 0.75, kMembershipTol);
  const Membership n = Fuzzify(kVelocityCentres, -0.55);
  EXPECT_EQ(n.lower, 0);
  EXPECT_NEAR(n.lower_certainty, 0.75, kMembershipTol);
}

TEST(FuzzyMembership, ExactlyAtACentreOnlyThatFunction) {
  for (int k = 0; k < 7; ++k) {
    const Membership m = Fuzzify(kVelocityCentres, kVelocityCentres[k]);
    EXPECT_EQ(m.lower, k);
    EXPECT_EQ(m.lower_certainty, 1.0);
  }
}

// Fig. 3.10: the outermost functions saturate at 1 when |v_o| > 0.6.
TEST(FuzzyMembership, OuterFunctionsSaturate) {
  for (const double v : {-0.6000001, -0.7, -3.0, -std::numeric_limits<double>::infinity()}) {
    const Membership m = Fuzzify(kVelocityCentres, v);
    EXPECT_EQ(m.lower, 0) << v;
    EXPECT_EQ(m.lower_certainty, 1.0) << v;
  }
  for (const double v : {0.6000001, 0.7, 3.0, std::numeric_limits<double>::infinity()}) {
    const Membership m = Fuzzify(kVelocityCentres, v);
    EXPECT_EQ(m.lower, 6) << v;  // the end function, fully
    EXPECT_EQ(m.lower_certainty, 1.0) << v;
  }
}

TEST(FuzzyMembership, NanHasNoCertainty) {
  EXPECT_TRUE(std::isnan(Fuzzify(kVelocityCentres, std::nan("")).lower_certainty));
}

// Unequal spacing: the triangles still reach zero at the neighbours' centres.
TEST(FuzzyMembership, UnequalSpacing) {
  const std::vector<double> c = {0.0, 1.0, 3.0};
  const Membership m = Fuzzify(c, 2.5);  // a quarter of the way back from 3 to 1
  EXPECT_EQ(m.lower, 1);
  EXPECT_NEAR(m.lower_certainty, 0.25, kMembershipTol);
}

TEST(FuzzyMembership, CheckCentresNamesTheInputAndTheCentre) {
  MembershipCentres m;
  m.centres[1] = {-0.6, -0.4, -0.4, 0.2};
  m.centres[2] = {0.0};
  m.centres[3] = {-0.2, std::nan(""), 0.2};
  const auto problems = CheckCentres(m);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("v_o: centre 3 (-0.4"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("dh_d: 1 centres"), std::string::npos) << problems[1];
  EXPECT_NE(problems[2].find("dv_d: centre 2 (nan) is not finite"), std::string::npos)
      << problems[2];
  m = MembershipCentres{};
  m.centres[0] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  ASSERT_EQ(CheckCentres(m).size(), 1u);
  EXPECT_NE(CheckCentres(m)[0].find("h_o: 10 centres"), std::string::npos);
}

}  // namespace
}  // namespace kurmet::control::fuzzy
