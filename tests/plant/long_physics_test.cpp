// Long physics checks (CTest label "long"): the fast suite's checks over longer runs, finer
// refinement ladders and wider sweeps. Each takes more than ~10 s in a Release build.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "drop_run.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::Num;

using control::HopEvent;
using DropResult = test::TrueDrop;
using test::HandLockedRobot;
using test::HandWorld;
using test::kEnergyDriftRel;
using test::kFirstOrderRatioMax;
using test::kFirstOrderRatioMin;
using test::LoadModel;
using test::NoDissipation;
using test::RestState;

// physics.md T10: perturbations of the drop height up to 10 um change the TOF by << 1 mm.
constexpr double kPredictabilityTol_m = 0.1e-3;
// Accuracy we accept from the production integrator; the gearbox smoothing must stay below.
constexpr double kBandEffectTol_m = 0.5e-3;

std::optional<double> FirstTofHeight(const DropResult& r) {
  for (const auto& e : r.events) {
    if (e.kind == HopEvent::Kind::kTof) return e.torso_height_m;
  }
  return std::nullopt;
}

DropResult Drop(const std::shared_ptr<const PlantModel>& model, const IntegratorSettings& s,
                double height = 0.60, double duration = 0.9) {
  control::DropSpec d;
  d.torso_height_m = height;
  d.duration_s = duration;
  return test::RunTrueDrop(model, d, s);
}

TEST(LongEnergyConservation, LockedLegsBounceForThirtySeconds) {
  const auto model = LoadModel(NoDissipation());
  const auto& p = model->parameters;
  const double e0 = 0.03;
  HybridState h = InitialHybridState(*model);
  for (int j = kRightHip; j <= kLeftKnee; ++j) h.joint_locked[j] = true;
  PlantSimulator sim(model, NamedIntegrator("reference"), RestState(*model, 0.0, e0), h);
  const test::HandRigid r = HandLockedRobot(p);
  const double scale =
      r.mass_kg * p.gravity_m_s2 * (HandWorld(p, e0, r.com_B).z() - HandWorld(p, 0.0, r.com_B).z());
  const double E0 = sim.Energy().total_j();
  double drift_10s = 0, drift = 0;
  for (int k = 0; k < 30000; ++k) {
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok());
    drift = std::max(drift, std::abs(sim.Energy().total_j() - E0));
    if (k == 9999) drift_10s = drift;
  }
  EXPECT_LT(drift, kEnergyDriftRel * scale) << drift << " J";
  // Errors of a stable method accumulate at most linearly in time: 3 times the time, at most
  // ~3 times the drift (x 5 for the randomness of the events).
  EXPECT_LT(drift, 5.0 * drift_10s + 1e-12 * scale);
}

TEST(LongEnergyConservation, WholeRobotForTenSeconds) {
  const auto model = LoadModel(NoDissipation());
  const HeldPose pose = MakeHeldPose(
      *model, StartPose{0.56, -10 * std::numbers::pi / 180, 10 * std::numbers::pi / 180});
  PlantSimulator sim(model, NamedIntegrator("reference"), pose.state, InitialHybridState(*model));
  const double E0 = sim.Energy().total_j();
  double drift = 0;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_TRUE(sim.TickWithCurrents({0, 0, 0, 0}).ok()) << "tick " << k;
    drift = std::max(drift, std::abs(sim.Energy().total_j() - E0));
  }
  const double scale = 15.0 * model->parameters.gravity_m_s2 * 0.06;
  EXPECT_LT(drift, 10.0 * kEnergyDriftRel * scale)
      << drift << " J";  // 10x the run of the fast test
}

TEST(LongConvergence, EulerLadderOnTheFrictionlessDrop) {
  const auto model = LoadModel({"ground.static_friction=0", "ground.kinetic_friction=0"});
  const auto ref = FirstTofHeight(Drop(model, NamedIntegrator("reference")));
  ASSERT_TRUE(ref);
  double previous = NAN;
  for (double h : {1e-4, 0.5e-4, 0.25e-4, 0.125e-4}) {
    IntegratorSettings s = NamedIntegrator("euler-0.1ms");
    s.fixed_step_s = h;
    const auto tof = FirstTofHeight(Drop(model, s));
    ASSERT_TRUE(tof);
    const double err = std::abs(*tof - *ref);
    if (!std::isnan(previous)) {
      EXPECT_GT(err / previous, kFirstOrderRatioMin) << "h " << h;
      EXPECT_LT(err / previous, kFirstOrderRatioMax) << "h " << h;
    }
    previous = err;
  }
}

TEST(LongPredictability, DropHeightSweep) {
  const auto model = LoadModel();
  for (const std::string name : {"default", "reference"}) {
    const auto base = FirstTofHeight(Drop(model, NamedIntegrator(name)));
    ASSERT_TRUE(base);
    for (int i = 1; i <= 40; ++i) {
      const double dh = 2.5e-7 * i;
      const auto tof = FirstTofHeight(Drop(model, NamedIntegrator(name), 0.60 + dh));
      ASSERT_TRUE(tof);
      EXPECT_LT(std::abs(*tof - *base), kPredictabilityTol_m) << name << " dh " << dh;
    }
  }
}

TEST(LongDeterminism, EveryNamedIntegratorRepeatsBitForBit) {
  const auto model = LoadModel();
  for (const auto& name : IntegratorNames()) {
    const DropResult a = Drop(model, NamedIntegrator(name), 0.60, 3.0);
    const DropResult b = Drop(model, NamedIntegrator(name), 0.60, 3.0);
    ASSERT_EQ(a.ok, b.ok) << name;
    ASSERT_EQ(a.events.size(), b.events.size()) << name;
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].kind, b.events[i].kind) << name;
      EXPECT_EQ(a.events[i].t_s, b.events[i].t_s) << name;
      EXPECT_EQ(a.events[i].torso_height_m, b.events[i].torso_height_m) << name;
    }
    EXPECT_EQ(a.settled_torso_height_m, b.settled_torso_height_m) << name;
  }
}

TEST(LongGearbox, SmoothingBandSweepConvergesToTheSwitch) {
  // Narrowing the band towards Eq. 2.21's switch, the frictionless drop's first TOF height
  // settles; the nominal band is within the accepted integration error of the narrowest.
  const double nominal_band = LoadModel()->parameters.gearbox.efficiency_band_motor_rad_s;
  std::vector<double> tof;
  for (double f : {1.0, 0.3, 0.1, 0.03, 0.01}) {
    const auto model = LoadModel({"gearbox.efficiency_band_motor_rad_s=" + Num(nominal_band * f),
                                  "ground.static_friction=0", "ground.kinetic_friction=0"});
    const auto h = FirstTofHeight(Drop(model, NamedIntegrator("reference")));
    ASSERT_TRUE(h) << f;
    tof.push_back(*h);
  }
  for (std::size_t i = 0; i < tof.size(); ++i)
    EXPECT_NEAR(tof[i], tof.back(), kBandEffectTol_m) << i;
  // Successive differences shrink (a converging sequence).
  EXPECT_LT(std::abs(tof[4] - tof[3]), std::abs(tof[1] - tof[0]));
}

}  // namespace
}  // namespace kurmet::plant
