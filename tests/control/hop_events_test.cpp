// Touchdown, lift-off and top-of-flight detection from tick samples (Sec. 3.1).
#include "control/hop_events.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace kurmet::control {
namespace {

// The detector interpolates the apex with a parabola: exact for constant acceleration, so
// only round-off remains (heights O(1 m), times O(1 s)).
constexpr double kApexTol = 1e-12;

struct Sample {
  double t, h, v;
  bool loaded;
};

std::vector<HopEvent> Detect(const std::vector<Sample>& samples,
                             TofDetection tof = TofDetection{.ballistic_fit = false}) {
  HopEventDetector d(tof);
  std::vector<HopEvent> events;
  for (const auto& s : samples) {
    HopEvent e;
    if (d.Update(s.t, s.h, s.v, s.loaded, &e)) events.push_back(e);
  }
  return events;
}

TEST(HopEvents, ApexOfABallisticFlightIsExact) {
  // h(t) = h0 + v0 t - g t^2 / 2 sampled at 1 kHz; apex at t = v0/g, h0 + v0^2/(2g), which
  // falls between two ticks.
  const double h0 = 0.5, v0 = 1.2345, g = 9.81, dt = 1e-3;
  std::vector<Sample> s;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * dt;
    s.push_back({t, h0 + v0 * t - 0.5 * g * t * t, v0 - g * t, false});
  }
  const auto events = Detect(s);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, HopEvent::Kind::kTof);
  EXPECT_NEAR(events[0].t_s, v0 / g, kApexTol);
  EXPECT_NEAR(events[0].torso_height_m, h0 + v0 * v0 / (2 * g), kApexTol);
}

TEST(HopEvents, TouchdownAndLiftoffAtTheFirstTickOfTheNewPhase) {
  std::vector<Sample> s;
  for (int k = 0; k < 10; ++k) s.push_back({k * 1e-3, 0.6 - k * 1e-3, -1.0, false});
  for (int k = 10; k < 20; ++k) s.push_back({k * 1e-3, 0.5, 0.0, true});
  for (int k = 20; k < 25; ++k) s.push_back({k * 1e-3, 0.5 + (k - 20) * 1e-3, 1.0, false});
  const auto events = Detect(s);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, HopEvent::Kind::kTouchdown);
  EXPECT_DOUBLE_EQ(events[0].t_s, 10e-3);
  EXPECT_EQ(events[1].kind, HopEvent::Kind::kLiftoff);
  EXPECT_DOUBLE_EQ(events[1].t_s, 20e-3);
  EXPECT_DOUBLE_EQ(events[1].torso_height_m, 0.5);
}

TEST(HopEvents, NoTofWhileLoadedOrFalling) {
  std::vector<Sample> s;
  // Stance with the height going over a maximum: not a flight apex.
  for (int k = 0; k < 20; ++k) s.push_back({k * 1e-3, 0.5, 0.01 * (10 - k), true});
  const auto events = Detect(s);
  for (const auto& e : events) EXPECT_NE(e.kind, HopEvent::Kind::kTof);
  // A drop released at rest never had a rising phase: no TOF either.
  std::vector<Sample> drop;
  for (int k = 0; k < 20; ++k)
    drop.push_back({k * 1e-3, 0.6 - 0.5 * 9.81 * k * k * 1e-6, -9.81 * k * 1e-3, false});
  EXPECT_TRUE(Detect(drop).empty());
}

TEST(HopEvents, OneTopOfFlightPerFlightEvenWhenTheVelocityWavers) {
  // A filtered velocity from quantised angles crosses zero more than once near the apex:
  // the flight still has one TOF, at the first crossing.
  std::vector<Sample> s;
  const double v[] = {0.3, 0.2, 0.1, -0.01, 0.02, -0.03, 0.01, -0.1, -0.2};
  for (int k = 0; k < 9; ++k) s.push_back({k * 1e-3, 0.6, v[k], false});
  const auto events = Detect(s);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, HopEvent::Kind::kTof);
  EXPECT_NEAR(events[0].t_s, 2e-3 + 1e-3 * 0.1 / 0.11, 1e-12);
  // The next flight has its own.
  s.push_back({9e-3, 0.5, -1.0, true});
  for (int k = 10; k < 19; ++k) s.push_back({k * 1e-3, 0.6, v[k - 10], false});
  const auto two = Detect(s);
  int tofs = 0;
  for (const auto& e : two) tofs += e.kind == HopEvent::Kind::kTof;
  EXPECT_EQ(tofs, 2);
}

TEST(HopEvents, ApexIsNeverBelowTheHighestHeightSeenInTheFlight) {
  // A velocity that lags the height (a filter's delay) turns negative 5 ticks after the
  // apex: the interpolated height there is below the apex, the highest sample is the apex.
  const double g = 9.81, dt = 1e-3, v0 = 1.0, lag = 5 * dt;
  std::vector<Sample> s;
  double highest = 0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * dt;
    const double h = 0.5 + v0 * t - 0.5 * g * t * t;
    highest = std::max(highest, h);
    s.push_back({t, h, v0 - g * (t - lag), false});
  }
  const auto events = Detect(s);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_DOUBLE_EQ(events[0].torso_height_m, highest);
  EXPECT_NEAR(events[0].t_s, v0 / g + lag, kApexTol);
}

TEST(HopEvents, KindNames) {
  EXPECT_EQ(EventKindName(HopEvent::Kind::kTouchdown), "touchdown");
  EXPECT_EQ(EventKindName(HopEvent::Kind::kLiftoff), "liftoff");
  EXPECT_EQ(EventKindName(HopEvent::Kind::kTof), "tof");
}

// The ballistic fit (Sec. 6.2): a flight of constant deceleration a (not g: the boom's
// inertia), heights quantised like the boom encoder's 1.36 mm, velocities withheld (zero):
// the apex comes from the heights alone, at the tick it happens.
TEST(HopEvents, BallisticFitFindsTheApexOfAQuantisedFlight) {
  const double a = 7.9, v0 = 1.1, h0 = 0.5, t_lo = 0.2, quantum = 0.00136;
  std::vector<Sample> samples;
  for (int k = 0; k <= 100; ++k) samples.push_back({0.001 * k, 0.45, 0.0, true});
  for (int k = 1; k <= 300; ++k) {
    const double tau = 0.001 * k;
    const double h = h0 + v0 * tau - 0.5 * a * tau * tau;
    samples.push_back({t_lo + tau, quantum * std::round(h / quantum), 0.0, false});
  }
  const std::vector<HopEvent> events = Detect(samples, TofDetection{.ballistic_fit = true});
  ASSERT_EQ(events.size(), 2u);  // lift-off, TOF (velocities are 0: only the fit can fire)
  EXPECT_EQ(events[1].kind, HopEvent::Kind::kTof);
  const double apex_t = t_lo + v0 / a, apex_h = h0 + v0 * v0 / (2 * a);
  EXPECT_NEAR(events[1].t_s, apex_t, 0.001);
  EXPECT_NEAR(events[1].torso_height_m, apex_h, 0.0005);
}

TEST(HopEvents, BallisticFitSeesNoApexInAReleaseFromRest) {
  std::vector<Sample> samples;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.001 * k;
    samples.push_back({t, 0.6 - 0.5 * 7.9 * t * t, -7.9 * t, false});
  }
  EXPECT_TRUE(Detect(samples, TofDetection{.ballistic_fit = true}).empty());
}

}  // namespace
}  // namespace kurmet::control
