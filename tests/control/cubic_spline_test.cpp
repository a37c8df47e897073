// The cubic-spline motor trajectory of App. B (Eq. B.1-B.3).
#include "control/cubic_spline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kurmet::control {
namespace {

// Round-off on motor-side values of order 100 rad (and rates of order 1e4 rad/s^2)
// evaluated as a Horner polynomial is below 1e-11; this leaves a margin of 100.
constexpr double kSplineTol = 1e-9;

struct SplineCase {
  const char* name;
  double t0_s;
  double start_rad;
  double start_rate_rad_s;
  double target_rad;
  double duration_s;
};

// Moves from rest and from motion, forwards and backwards, short and long.
constexpr SplineCase kCases[] = {
    {"thrust from rest", 0.0, 0.0, 0.0, 60.0, 0.150},
    {"negative move, late start", 1.234, 12.5, 0.0, -47.5, 0.200},
    {"moving start", 0.5, -3.0, 250.0, 10.0, 0.100},
    {"reversing start", 2.0, 5.0, -400.0, 5.0, 0.060},
    {"long small move", 0.0, 1.0, 0.0, 1.001, 5.0},
};

CubicSpline Make(const SplineCase& c) {
  return CubicSpline(c.t0_s, c.start_rad, c.start_rate_rad_s, c.target_rad, c.duration_s);
}

double End(const SplineCase& c) {
  return c.t0_s + c.duration_s;
}

// Eq. B.1: the four constraints.
TEST(CubicSpline, MeetsTheBoundaryConditions) {
  for (const SplineCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const CubicSpline s = Make(c);
    EXPECT_NEAR(s.Position(c.t0_s), c.start_rad, kSplineTol);
    EXPECT_NEAR(s.Rate(c.t0_s), c.start_rate_rad_s, kSplineTol);
    EXPECT_NEAR(s.Position(End(c)), c.target_rad, kSplineTol);
    EXPECT_NEAR(s.Rate(End(c)), 0.0, kSplineTol);
    EXPECT_DOUBLE_EQ(s.target_rad(), c.target_rad);
  }
}

// The polynomial of Eq. B.2 with the coefficients of Eq. B.3, written out independently.
// The thesis prints a3 = -2/T^3 (theta_md - theta_m0) - 1/T^2 theta_m0'; with that sign the
// trajectory would end at theta_md - 2 theta_m0' T with rate -6 theta_m0', so the
// constraints of Eq. B.1 fix the sign of the rate term to +, as control/cubic_spline.cpp has.
TEST(CubicSpline, FollowsEquationsB2AndB3) {
  for (const SplineCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const CubicSpline s = Make(c);
    const double T = c.duration_s, d = c.target_rad - c.start_rad, w0 = c.start_rate_rad_s;
    const double a0 = c.start_rad;
    const double a1 = w0;
    const double a2 = 3.0 / (T * T) * d - 2.0 / T * w0;
    const double a3 = -2.0 / (T * T * T) * d + 1.0 / (T * T) * w0;
    for (int i = 0; i < 20; ++i) {  // t0 <= t < t0 + T: the polynomial branch
      const double tau = T * i / 20.0;
      const double t = c.t0_s + tau;
      EXPECT_NEAR(s.Position(t), a0 + a1 * tau + a2 * tau * tau + a3 * tau * tau * tau, kSplineTol)
          << "tau = " << tau;
      EXPECT_NEAR(s.Rate(t), a1 + 2.0 * a2 * tau + 3.0 * a3 * tau * tau, kSplineTol)
          << "tau = " << tau;
      EXPECT_NEAR(s.Acceleration(t), 2.0 * a2 + 6.0 * a3 * tau, kSplineTol) << "tau = " << tau;
    }
  }
}

// Eq. B.2, second branch: from t0 + T on, the trajectory holds the target at rest.
TEST(CubicSpline, RestsAtTheTargetAndHoldsAfterT) {
  for (const SplineCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const CubicSpline s = Make(c);
    EXPECT_FALSE(s.Finished(End(c) - 1e-6));
    for (double after : {0.0, 1e-9, 1e-3, 0.5, 10.0, 1e4}) {
      const double t = End(c) + after;
      EXPECT_TRUE(s.Finished(t)) << "t = " << t;
      EXPECT_DOUBLE_EQ(s.Position(t), c.target_rad) << "t = " << t;
      EXPECT_DOUBLE_EQ(s.Rate(t), 0.0) << "t = " << t;
      EXPECT_DOUBLE_EQ(s.Acceleration(t), 0.0) << "t = " << t;
    }
  }
}

// Before t0 the trajectory has not started: it stays at the start position.
TEST(CubicSpline, StaysAtTheStartBeforeT0) {
  for (const SplineCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const CubicSpline s = Make(c);
    EXPECT_NEAR(s.Position(c.t0_s - 0.25), c.start_rad, kSplineTol);
    EXPECT_FALSE(s.Finished(c.t0_s - 0.25));
  }
}

// Position and rate are continuous everywhere, including at t0 + T where the polynomial
// hands over to the hold: on a fine grid across the whole trajectory neither changes by
// more than its derivative bound allows over one grid step (a jump would be O(1), not O(h)).
TEST(CubicSpline, PositionAndRateAreContinuous) {
  for (const SplineCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const CubicSpline s = Make(c);
    const double t_begin = c.t0_s, t_end = End(c) + 0.5 * c.duration_s;
    const int n = 20000;
    const double h = (t_end - t_begin) / n;
    double max_rate = 0, max_acceleration = 0;
    for (int i = 0; i <= n; ++i) {
      max_rate = std::max(max_rate, std::abs(s.Rate(t_begin + i * h)));
      max_acceleration = std::max(max_acceleration, std::abs(s.Acceleration(t_begin + i * h)));
    }
    for (int i = 0; i < n; ++i) {
      const double t = t_begin + i * h;
      ASSERT_LE(std::abs(s.Position(t + h) - s.Position(t)), 1.01 * max_rate * h + kSplineTol)
          << "position jumps at t = " << t;
      ASSERT_LE(std::abs(s.Rate(t + h) - s.Rate(t)), 1.01 * max_acceleration * h + kSplineTol)
          << "rate jumps at t = " << t;
    }
    // Approaching the end from the left reaches the held values.
    const double eps = 1e-7;
    EXPECT_NEAR(s.Position(End(c) - eps), c.target_rad, 1.01 * max_rate * eps + kSplineTol);
    EXPECT_NEAR(s.Rate(End(c) - eps), 0.0, 1.01 * max_acceleration * eps + kSplineTol);
  }
}

// Rate is the time derivative of position, and acceleration that of rate.
TEST(CubicSpline, DerivativesAreConsistent) {
  for (const SplineCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const CubicSpline s = Make(c);
    const double h = 1e-6 * c.duration_s;
    const double rate_scale =
        1.0 + std::abs(c.target_rad - c.start_rad) / c.duration_s + std::abs(c.start_rate_rad_s);
    for (int i = 1; i < 10; ++i) {
      const double t = c.t0_s + c.duration_s * i / 10.0;
      EXPECT_NEAR((s.Position(t + h) - s.Position(t - h)) / (2 * h), s.Rate(t), 1e-5 * rate_scale);
      EXPECT_NEAR((s.Rate(t + h) - s.Rate(t - h)) / (2 * h), s.Acceleration(t),
                  1e-5 * rate_scale / c.duration_s);
    }
  }
}

// From rest, the cubic is monotonic and peaks at 3/2 of the mean rate at mid-time.
TEST(CubicSpline, FromRestIsMonotonicWithPeakRateAtMidTime) {
  const double t0 = 0.3, T = 0.15, start = 2.0, target = 62.0;
  const CubicSpline s(t0, start, 0.0, target, T);
  double previous = s.Position(t0);
  for (int i = 1; i <= 1000; ++i) {
    const double p = s.Position(t0 + T * i / 1000.0);
    ASSERT_GE(p, previous - kSplineTol) << "overshoot or reversal at step " << i;
    previous = p;
  }
  EXPECT_NEAR(s.Rate(t0 + 0.5 * T), 1.5 * (target - start) / T, 1e-6);
  EXPECT_NEAR(s.Acceleration(t0 + 0.5 * T), 0.0, 1e-6);
}

TEST(CubicSpline, HoldStaysPutForever) {
  const CubicSpline s = CubicSpline::Hold(-7.25);
  for (double t : {-1.0, 0.0, 0.001, 3.0, 1e6}) {
    EXPECT_DOUBLE_EQ(s.Position(t), -7.25) << "t = " << t;
    EXPECT_DOUBLE_EQ(s.Rate(t), 0.0) << "t = " << t;
    EXPECT_DOUBLE_EQ(s.Acceleration(t), 0.0) << "t = " << t;
  }
  EXPECT_DOUBLE_EQ(s.target_rad(), -7.25);
  EXPECT_TRUE(s.Finished(0.0));
}

TEST(CubicSpline, RejectsADurationThatIsNotPositive) {
  for (double bad : {0.0, -0.0, -1.0, -1e-12, std::numeric_limits<double>::quiet_NaN(),
                     -std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(CubicSpline(0.0, 0.0, 0.0, 1.0, bad), std::invalid_argument) << "duration " << bad;
  }
  EXPECT_NO_THROW(CubicSpline(0.0, 0.0, 0.0, 1.0, 1e-6));
}

}  // namespace
}  // namespace kurmet::control
