// The host-side estimators (App. C, Sec. 6.2) against things computed apart from them: the
// Butterworth filter's analytic response, a ballistic flight written out by hand and
// quantised as the encoders would, and the simulator's ground truth on the drop and the
// scripted hop (only the tests see it; the controllers never do).
#include "control/host_estimator.hpp"
#include "tests/control/nominal_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "control/drop.hpp"
#include "control/low_pass_filter.hpp"
#include "control/runner.hpp"
#include "control/scripted_hop.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_sample.hpp"
#include "plant/sensors.hpp"
#include "plant/simulated_robot.hpp"

namespace kurmet::control {
namespace {

using testing::NominalModel;

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;      // the 1 kHz host tick
constexpr double kCutoffHz = 30;  // EstimatorSettings' default

// The steady-state gain of the filter for a sinusoid at f, measured by running it.
double MeasuredGain(double f_hz) {
  LowPassFilter filter(kCutoffHz, 1.0 / kDt);
  double peak = 0;
  for (int k = 0; k < 20000; ++k) {
    const double y = filter.Update(std::sin(2 * kPi * f_hz * k * kDt));
    if (k > 10000) peak = std::max(peak, std::abs(y));
  }
  return peak;
}

TEST(LowPassFilter, ButterworthResponse) {
  // |H| = 1 at DC, 1/sqrt(2) at the (pre-warped) cut-off, and for the analog prototype
  // 1/sqrt(1 + (f/fc)^4) well below Nyquist; sampled sinusoids peak within (2 pi f dt)^2 / 8
  // of their amplitude, hence the tolerances.
  LowPassFilter filter(kCutoffHz, 1.0 / kDt);
  double y = 0;
  for (int k = 0; k < 2000; ++k) y = filter.Update(0.7);
  EXPECT_NEAR(y, 0.7, 1e-12);
  EXPECT_NEAR(MeasuredGain(kCutoffHz), 1.0 / std::sqrt(2.0), 5e-3);
  EXPECT_NEAR(MeasuredGain(3.0), 1.0 / std::sqrt(1.0 + std::pow(3.0 / kCutoffHz, 4)), 1e-3);
  EXPECT_LT(MeasuredGain(200.0), 0.03);  // -40 dB/decade: (30/200)^2 = 0.0225, less near Nyquist
  EXPECT_THROW(LowPassFilter(600, 1000), std::invalid_argument);
}

// Readings of the robot hanging in the air with the boom at elevation e and yaw psi.
plant::SensorReadings Readings(const plant::PlantModel& m, double t, double elevation, double yaw) {
  const auto& s = m.parameters.sensors;
  plant::SensorReadings r;
  r.t_s = t;
  r.boom_pitch_counts = plant::AngleToCounts(elevation + 0.5 * kPi, s.boom_encoder_counts_per_rev);
  r.boom_yaw_counts = plant::AngleToCounts(yaw, s.boom_encoder_counts_per_rev);
  r.joint_potentiometer_adc.fill(2048);
  return r;
}

TEST(HostEstimator, BallisticFlightFromQuantisedEncoders) {
  // The boom swings up and over like a ballistic torso (constant angular deceleration) while
  // it yaws at a constant rate. Eq. C.1 gives the height to within half an encoder count at
  // the torso radius; the velocities are the true ones delayed by the filter's group delay
  // at low frequency, sqrt(2) / (2 pi fc), plus half a tick for the backward difference (a
  // linear rate passes through a linear-phase-at-DC filter delayed, exactly in steady
  // state); the quantisation noise that remains is bounded by half a count over the filter's
  // settling.
  const auto model = NominalModel();
  const double R = model->torso_centre_radius_m;
  const double q = 2 * kPi / model->parameters.sensors.boom_encoder_counts_per_rev;
  const double e0 = 0.02, rate0 = 0.6, decel = 9.81 / R, yaw_rate = 0.25;
  const auto elevation = [&](double t) { return e0 + rate0 * t - 0.5 * decel * t * t; };
  const auto elevation_rate = [&](double t) { return rate0 - decel * t; };
  const double delay_s = std::sqrt(2.0) / (2 * kPi * kCutoffHz) + 0.5 * kDt;
  // Half a count of angle differenced over a tick is R q / (2 dt) = 0.68 m/s at the torso;
  // the filter passes about a tenth of that peak-to-peak noise (observed 0.03 m/s RMS).
  constexpr double kVelocityNoise_m_s = 0.1;
  constexpr double kSettle_s = 0.05;  // > 6 filter time constants (1 / (0.707 x 2 pi fc))

  HostEstimator estimator(*model);
  double worst_height = 0, worst_vertical = 0, worst_horizontal = 0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * kDt;
    const Observation o = estimator.Update(Readings(*model, t, elevation(t), yaw_rate * t));
    worst_height = std::max(worst_height,
                            std::abs(o.torso.height_m - plant::TorsoHeight(*model, elevation(t))));
    if (t < kSettle_s) continue;
    const double td = t - delay_s;
    const double want_vertical = R * std::cos(elevation(td)) * elevation_rate(td);
    const double want_horizontal = R * std::cos(elevation(td)) * yaw_rate;  // Eq. C.2
    worst_vertical =
        std::max(worst_vertical, std::abs(o.torso.vertical_velocity_m_s - want_vertical));
    worst_horizontal =
        std::max(worst_horizontal, std::abs(o.torso.horizontal_velocity_m_s - want_horizontal));
  }
  EXPECT_LE(worst_height, 0.5 * q * R + 1e-12);
  EXPECT_LT(worst_vertical, kVelocityNoise_m_s);
  EXPECT_LT(worst_horizontal, kVelocityNoise_m_s);
}

TEST(HostEstimator, FootSwitchesAreDebounced) {
  // Touchdown after 2 closed readings, lift-off after 5 open ones; shorter flickers are
  // ignored, and either foot on the ground is a stance.
  const auto model = NominalModel();
  EstimatorSettings settings;
  ASSERT_EQ(settings.touchdown_debounce_ticks, 2);
  ASSERT_EQ(settings.liftoff_debounce_ticks, 5);
  HostEstimator estimator(*model, settings);
  // Right foot switch per tick; the left stays open.
  const int right[] = {0, 0, 1, 0, 1, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1};
  const bool want[] = {0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0};
  for (int k = 0; k < 18; ++k) {
    plant::SensorReadings r = Readings(*model, k * kDt, 0.0, 0.0);
    r.foot_contact = {right[k] == 1, false};
    const Observation o = estimator.Update(r);
    EXPECT_EQ(o.torso.foot_contact[0], want[k]) << "tick " << k;
    EXPECT_EQ(o.torso.feet_on_ground, want[k]) << "tick " << k;
    EXPECT_FALSE(o.torso.foot_contact[1]);
    if (k == 5) {
      ASSERT_TRUE(o.event) << "touchdown at the second closed reading in a row";
      EXPECT_EQ(o.event->kind, HopEvent::Kind::kTouchdown);
    }
    if (k == 16) {
      ASSERT_TRUE(o.event) << "lift-off at the fifth open reading in a row";
      EXPECT_EQ(o.event->kind, HopEvent::Kind::kLiftoff);
    }
  }
  EXPECT_FALSE(CheckEstimatorSettings(settings, kDt).size());
  settings.velocity_cutoff_hz = 500;
  settings.liftoff_debounce_ticks = 0;
  const auto problems = CheckEstimatorSettings(settings, kDt);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].rfind("velocity_cutoff_hz: 500 is outside the allowed range (0, 500)", 0),
            0u)
      << problems[0];
  EXPECT_EQ(problems[1].rfind("liftoff_debounce_ticks: 0 is outside the allowed range [1, ", 0), 0u)
      << problems[1];
}

// Runs a controller on the simulated robot and compares, tick by tick, what the host
// estimates with the simulator's state, and the host's events with the true ones.
struct Comparison {
  double worst_height_m = 0;
  double worst_flight_velocity_m_s = 0;  // against the truth delayed by the filter
  std::vector<HopEvent> host, truth;
};

Comparison CompareWithGroundTruth(Controller& controller) {
  const auto model = NominalModel();
  plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
  const double delay_s = std::sqrt(2.0) / (2 * kPi * kCutoffHz) + 0.5 * kDt;
  const long delay_ticks = std::lround(delay_s / kDt);
  Comparison c;
  HopEventDetector truth(
      TofDetection{.ballistic_fit = false});  // exact velocities: the sign change
  std::vector<double> true_velocity;
  long flight_ticks = 0;  // consecutive ticks of true flight
  RunHooks hooks;
  hooks.on_observation = [&](const Observation& o, bool) {
    const plant::TorsoObservation t = plant::ObserveTorso(robot.simulator());
    c.worst_height_m = std::max(c.worst_height_m, std::abs(o.torso.height_m - t.torso_height_m));
    true_velocity.push_back(t.torso_vertical_velocity_m_s);
    flight_ticks = t.feet_on_ground ? 0 : flight_ticks + 1;
    // Ballistic for 50 ms: the filter has settled on the flight's constant deceleration.
    if (flight_ticks > 50) {
      const double delayed = true_velocity[true_velocity.size() - 1 - delay_ticks];
      c.worst_flight_velocity_m_s =
          std::max(c.worst_flight_velocity_m_s, std::abs(o.torso.vertical_velocity_m_s - delayed));
    }
    HopEvent e;
    if (truth.Update(t.t_s, t.torso_height_m, t.torso_vertical_velocity_m_s, t.feet_on_ground,
                     &e)) {
      c.truth.push_back(e);
    }
  };
  const RunResult r = RunController(robot, *model, controller, hooks);
  EXPECT_EQ(r.end, RunResult::End::kCompleted) << r.message;
  c.host = r.events;
  // The figures of docs/CONTROL.md.
  std::printf(
      "  worst height error %.2f mm, worst flight velocity error %.3f m/s (against the "
      "truth %ld ms earlier)\n",
      1e3 * c.worst_height_m, c.worst_flight_velocity_m_s, delay_ticks);
  for (std::size_t i = 0; i < c.host.size() && i < c.truth.size(); ++i) {
    std::printf("  %-9s host - truth: %+5.1f ms, %+6.2f mm\n",
                EventKindName(c.host[i].kind).c_str(), 1e3 * (c.host[i].t_s - c.truth[i].t_s),
                1e3 * (c.host[i].torso_height_m - c.truth[i].torso_height_m));
  }
  return c;
}

void ExpectEventsMatchTheTruth(const Comparison& c, double q_height_m) {
  // Touchdown: the switch closes above 5 N, a tick or two after the first point touches
  // (the ground spring gives 17.5 N per mm per point), then the 2-tick debounce.
  constexpr double kTouchdownLag_s = 4e-3;
  // Lift-off: the switch opens below 5 N, slightly before the last point leaves, then the
  // 5-tick debounce.
  constexpr double kLiftoffSkew_s = 6e-3;
  // TOF: the vertical velocity lags by the filter's delay (8 ms); its zero crossing moves by
  // the filtered noise (0.1 m/s) over g, 10 ms. The TOF height is the highest reading of
  // the flight: within half a count of the apex, less the fall over a tick.
  const double delay_s = std::sqrt(2.0) / (2 * kPi * kCutoffHz) + 0.5 * kDt;
  constexpr double kTofNoise_s = 10e-3;
  constexpr double kTofHeightTol_m = 2e-3;  // the bound; the quantisation gives 0.7 mm
  ASSERT_EQ(c.host.size(), c.truth.size()) << "the host must see the same hops";
  for (std::size_t i = 0; i < c.host.size(); ++i) {
    const HopEvent& h = c.host[i];
    const HopEvent& t = c.truth[i];
    ASSERT_EQ(h.kind, t.kind) << "event " << i;
    switch (h.kind) {
      case HopEvent::Kind::kTouchdown:
        EXPECT_GE(h.t_s, t.t_s) << "event " << i;
        EXPECT_LE(h.t_s, t.t_s + kTouchdownLag_s) << "event " << i;
        break;
      case HopEvent::Kind::kLiftoff:
        EXPECT_NEAR(h.t_s, t.t_s, kLiftoffSkew_s) << "event " << i;
        break;
      case HopEvent::Kind::kTof:
        EXPECT_NEAR(h.t_s, t.t_s + delay_s, kTofNoise_s) << "event " << i;
        EXPECT_NEAR(h.torso_height_m, t.torso_height_m, kTofHeightTol_m) << "event " << i;
        EXPECT_LE(std::abs(h.torso_height_m - t.torso_height_m), q_height_m + 1e-4)
            << "event " << i;
        break;
    }
  }
}

// The whole comparison for one run: every tick's height within half a boom count, the
// flight velocity within the filter's noise, and the host's events those of the truth.
void ExpectHostMatchesTheTruth(Controller& controller, std::size_t true_events) {
  const auto model = NominalModel();
  const double q_height_m = 0.5 * 2 * kPi / model->parameters.sensors.boom_encoder_counts_per_rev *
                            model->torso_centre_radius_m;
  const Comparison c = CompareWithGroundTruth(controller);
  EXPECT_LE(c.worst_height_m, q_height_m + 1e-12);
  EXPECT_LT(c.worst_flight_velocity_m_s, 0.1);
  ASSERT_EQ(c.truth.size(), true_events);
  ExpectEventsMatchTheTruth(c, q_height_m);
}

TEST(HostEstimator, MatchesTheGroundTruthOnTheDrop) {
  DropController drop(DropSpec{});
  ExpectHostMatchesTheTruth(drop, 4);  // touchdown, lift-off, TOF, touchdown
}

TEST(HostEstimator, MatchesTheGroundTruthOnTheScriptedHop) {
  ScriptedHopController hop(ScriptedHopSpec{});
  ExpectHostMatchesTheTruth(hop, 3);  // touchdown, lift-off, TOF
}

}  // namespace
}  // namespace kurmet::control
