// The hop velocity's two estimators (control/hopping/flight_velocity.hpp) on flights whose
// velocity is known: exact motions, and constant-velocity flights quantised to the boom yaw
// encoder's count at the torso as the host reads them.
#include "control/hopping/flight_velocity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace kurmet::control {
namespace {

constexpr double kFlightTick_s = 0.001;

// Feeds positions x(k ms), k = 0..ticks, as the state machine does: lift-off, then each
// tick's displacement over the period.
template <class Position>
FlightVelocity FlyFromLiftoff(int ticks, Position x) {
  FlightVelocity f;
  f.Start();
  for (int k = 1; k <= ticks; ++k)
    f.AddTick((x(k * kFlightTick_s) - x((k - 1) * kFlightTick_s)) / kFlightTick_s, kFlightTick_s);
  return f;
}

TEST(FlightVelocity, AConstantlyDeceleratingFlightGivesItsMeanVelocityBothWays) {
  // x = v0 t + a t^2 / 2 over T: the mean velocity is v0 + a T / 2. On a uniform grid the
  // least-squares slope of a parabola is its chord's (t^2 = u^2 + u T + T^2 / 4 with u = t - T/2
  // symmetric, so cov(t, t^2) = T var(t)): both estimators must give the mean.
  const double v0 = 0.45, a = -0.8, T = 0.150;
  const FlightVelocity f = FlyFromLiftoff(150, [&](double t) { return v0 * t + 0.5 * a * t * t; });
  EXPECT_NEAR(f.EndpointMean(), v0 + a * T / 2, 1e-12);
  EXPECT_NEAR(f.LeastSquaresSlope(), v0 + a * T / 2, 1e-12);
}

TEST(FlightVelocity, OnQuantisedReadingsTheSlopeResolvesFarBelowOneCountOverTheFlight) {
  // One boom count (10 000 a turn) at L + l/2 = 2.17 m is 1.36 mm; over a 150 ms flight that is
  // 0.91 cm/s, the endpoints' resolution. Flights at 0.2-0.6 m/s (either way) with the count's
  // phase at lift-off spread over a count: the endpoints' error is the difference of two
  // quantisation errors, RMS 1/sqrt(6) = 0.41 of that resolution; every reading is a sample of
  // the line, so the slope's must be a small fraction of it.
  const double count_m = 2 * std::numbers::pi / 10000 * 2.17;
  const double T = 0.150;
  const double resolution_m_s = count_m / T;
  double endpoint_sq = 0, slope_sq = 0, slope_worst = 0;
  int flights = 0;
  for (int i = 0; i <= 80; ++i) {
    const double v = (i % 2 ? -1 : 1) * (0.2 + 0.4 * (i / 2) / 40.0);
    for (int j = 0; j < 20; ++j) {
      const double phase = (j + 0.5) / 20;
      const FlightVelocity f = FlyFromLiftoff(
          150, [&](double t) { return count_m * std::floor(v * t / count_m + phase); });
      const double endpoint = f.EndpointMean() - v, slope = f.LeastSquaresSlope() - v;
      endpoint_sq += endpoint * endpoint;
      slope_sq += slope * slope;
      slope_worst = std::max(slope_worst, std::abs(slope));
      ++flights;
    }
  }
  const double endpoint_rms = std::sqrt(endpoint_sq / flights) / resolution_m_s;
  const double slope_rms = std::sqrt(slope_sq / flights) / resolution_m_s;
  EXPECT_NEAR(endpoint_rms, 1 / std::sqrt(6.0), 0.05);
  EXPECT_LT(slope_rms, 0.1) << "RMS, in counts over the flight";
  EXPECT_LT(slope_worst / resolution_m_s, 0.5) << "worst, in counts over the flight";
}

TEST(FlightVelocity, NoTickIsAtRestAndOneTickIsThatTicksVelocityBothWays) {
  FlightVelocity f;
  f.Start();
  EXPECT_EQ(f.EndpointMean(), 0.0);
  EXPECT_EQ(f.LeastSquaresSlope(), 0.0);
  f.AddTick(0.3, kFlightTick_s);
  EXPECT_DOUBLE_EQ(f.EndpointMean(), 0.3);
  EXPECT_DOUBLE_EQ(f.LeastSquaresSlope(), 0.3);
}

}  // namespace
}  // namespace kurmet::control
