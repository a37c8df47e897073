// The guard root locator against guards whose roots are known in closed form.
#include "plant/root_locator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace kurmet::plant {
namespace {

constexpr double kTolerance_s = 1e-10;

std::vector<double> At(const std::function<void(double, double*)>& g, int n, double t) {
  std::vector<double> v(n);
  g(t, v.data());
  return v;
}

RootLocation Locate(const std::function<void(double, double*)>& g, int n, double t0, double t1) {
  return LocateFirstRoot(t0, At(g, n, t0), t1, At(g, n, t1), g, kTolerance_s);
}

TEST(RootLocator, LinearGuardIsLocatedJustPastItsRootRising) {
  const auto g = [](double t, double* out) { out[0] = t - 0.3; };
  const RootLocation r = Locate(g, 1, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_GE(r.t_s, 0.3);
  EXPECT_LE(r.t_s, 0.3 + kTolerance_s);
  EXPECT_EQ(r.direction[0], +1);
  EXPECT_GE(r.g[0], 0.0);  // the guard has its new sign at the returned time
}

TEST(RootLocator, CurvedGuardFallingThroughZero) {
  const auto g = [](double t, double* out) { out[0] = std::cos(t); };
  const RootLocation r = Locate(g, 1, 0.0, 2.0);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.t_s, std::numbers::pi / 2, kTolerance_s);
  EXPECT_GE(r.t_s, std::numbers::pi / 2);
  EXPECT_EQ(r.direction[0], -1);
  EXPECT_LE(r.guard_evaluations, 12);
}

TEST(RootLocator, TheEarliestOfSeveralCrossingsWins) {
  const auto g = [](double t, double* out) {
    out[0] = t - 0.7;  // crosses later
    out[1] = 0.4 - t;  // crosses first
    out[2] = 1.0;      // never
  };
  const RootLocation r = Locate(g, 3, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.t_s, 0.4, kTolerance_s);
  EXPECT_EQ(r.direction, (std::vector<int>{0, -1, 0}));
}

TEST(RootLocator, SimultaneousCrossingsAreReportedTogether) {
  const auto g = [](double t, double* out) {
    out[0] = t - 0.25;
    out[1] = 2.0 * (0.25 - t);
  };
  const RootLocation r = Locate(g, 2, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.direction, (std::vector<int>{+1, -1}));
}

TEST(RootLocator, NoSignChangeIsNoRoot) {
  const auto g = [](double t, double* out) { out[0] = 1.0 + t * t; };
  const RootLocation r = Locate(g, 1, 0.0, 1.0);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.t_s, 1.0);
  EXPECT_EQ(r.guard_evaluations, 0);
}

TEST(RootLocator, AGuardThatStartsAtZeroWasJustHandled) {
  // A restart at a located root leaves the guard at (or numerically at) zero; moving away
  // from it is not a new crossing.
  const auto g = [](double t, double* out) { out[0] = t; };
  EXPECT_FALSE(Locate(g, 1, 0.0, 1.0).found);
  EXPECT_FALSE(GuardCrossed(0.0, -1.0));
  EXPECT_TRUE(GuardCrossed(1.0, 0.0));
  EXPECT_TRUE(GuardCrossed(-1.0, 0.0));
}

TEST(RootLocator, SteepNonlinearGuardStillConvergesToTolerance) {
  // Regula falsi alone would creep from one side; the Anderson-Bjorck weights must close
  // the bracket from both, and quickly (plain regula falsi takes hundreds of evaluations,
  // the Illinois weights 32).
  const auto g = [](double t, double* out) { out[0] = std::exp(20.0 * t) - 2.0; };
  const RootLocation r = Locate(g, 1, 0.0, 1.0);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.t_s, std::log(2.0) / 20.0, kTolerance_s);
  EXPECT_LE(r.guard_evaluations, 16);
}

}  // namespace
}  // namespace kurmet::plant
