// The incremental sine/cosine against libm over the steps the integrator takes.
#include "plant/incremental_sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace kurmet::plant {
namespace {

TEST(IncrementalSinCos, AgreesWithLibmToAFewUlpsAlongAWalk) {
  IncrementalSinCos sc;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.03, 0.03);
  double angle = 0.4;
  for (int i = 0; i < 100000; ++i) {
    angle += step(rng);
    double s = 0, c = 0;
    sc.Evaluate(angle, s, c);
    ASSERT_NEAR(s, std::sin(angle), 4e-16) << angle;
    ASSERT_NEAR(c, std::cos(angle), 4e-16) << angle;
  }
}

TEST(IncrementalSinCos, FarJumpsReanchorExactly) {
  IncrementalSinCos sc;
  for (double angle : {0.0, 3.0, -2.0, 1e-3, 100.0}) {
    double s = 0, c = 0;
    sc.Evaluate(angle, s, c);
    EXPECT_EQ(s, std::sin(angle));
    EXPECT_EQ(c, std::cos(angle));
  }
}

TEST(IncrementalSinCos, WorstStepInsideTheRange) {
  IncrementalSinCos sc;
  double s = 0, c = 0;
  sc.Evaluate(1.0, s, c);
  for (double d : {IncrementalSinCos::kMaxStepRad, -IncrementalSinCos::kMaxStepRad, 1e-9}) {
    sc.Evaluate(1.0 + d, s, c);
    EXPECT_NEAR(s, std::sin(1.0 + d), 4e-16);
    EXPECT_NEAR(c, std::cos(1.0 + d), 4e-16);
  }
}

}  // namespace
}  // namespace kurmet::plant
