// T10 (physics.md §5) and determinism: the drop test of Sec. 2.5.2 under step refinement, the
// production integrator against the reference, and bit-identical repeats.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include "drop_run.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using control::HopEvent;
using test::kFirstOrderRatioMax;
using test::kFirstOrderRatioMin;
using test::LoadModel;
using DropResult = test::TrueDrop;

// Accuracy required of the production integrator: TOF height within 0.5 mm of the reference.
constexpr double kDefaultTofTol_m = 0.5e-3;
// With friction the stance amplifies small differences (stick/slip of the sliding feet):
// the TOF height scatters by up to ~0.1 mm under perturbations of 1e-6 of the state (see
// TofHeightIsPredictable), so convergence of a first-order method cannot be seen below that.
constexpr double kFrictionScatter_m = 0.1e-3;
// physics.md T10 (Chung & Pollard): perturbing the drop height by up to 10 um must change the
// TOF height by much less than 1 mm.
constexpr double kPredictabilityTol_m = 0.1e-3;

constexpr double kDropDuration_s = 0.9;  // the first touchdown, lift-off and TOF

std::optional<HopEvent> FirstTof(const DropResult& r) {
  for (const auto& e : r.events) {
    if (e.kind == HopEvent::Kind::kTof) return e;
  }
  return std::nullopt;
}

DropResult Drop(const std::shared_ptr<const PlantModel>& model, const IntegratorSettings& s,
                double height = 0.60) {
  control::DropSpec d;
  d.torso_height_m = height;
  d.duration_s = kDropDuration_s;
  return test::RunTrueDrop(model, d, s);
}

IntegratorSettings Euler(double step_s) {
  IntegratorSettings s = NamedIntegrator("euler-0.1ms");
  s.name = "euler";
  s.fixed_step_s = step_s;
  return s;
}

struct TofErrors {
  double euler_100us, euler_50us, default_1ms;
};

/// First-TOF height errors against the reference for Euler at 0.1 and 0.05 ms and the default.
TofErrors DropTofErrors(const std::shared_ptr<const PlantModel>& model) {
  const DropResult ref = Drop(model, NamedIntegrator("reference"));
  const DropResult e1 = Drop(model, Euler(1e-4));
  const DropResult e05 = Drop(model, Euler(0.5e-4));
  const DropResult def = Drop(model, NamedIntegrator("default"));
  for (const DropResult* r : {&ref, &e1, &e05, &def}) EXPECT_TRUE(r->ok) << r->message;
  const auto tof_ref = FirstTof(ref), tof_e1 = FirstTof(e1), tof_e05 = FirstTof(e05),
             tof_def = FirstTof(def);
  EXPECT_TRUE(tof_ref && tof_e1 && tof_e05 && tof_def)
      << "set-up: the drop should bounce into a flight";
  if (!(tof_ref && tof_e1 && tof_e05 && tof_def)) return {NAN, NAN, NAN};
  // The bounce rises above the touchdown height (a real flight phase), and every method sees
  // the same touchdown, lift-off, TOF sequence.
  EXPECT_EQ(ref.events.front().kind, HopEvent::Kind::kTouchdown);
  EXPECT_GT(tof_ref->torso_height_m, ref.events.front().torso_height_m);
  for (const DropResult* r : {&e1, &e05, &def}) {
    EXPECT_GE(r->events.size(), 3u);
    for (std::size_t i = 0; i < 3 && i < r->events.size(); ++i)
      EXPECT_EQ(r->events[i].kind, ref.events[i].kind) << i;
  }
  return {std::abs(tof_e1->torso_height_m - tof_ref->torso_height_m),
          std::abs(tof_e05->torso_height_m - tof_ref->torso_height_m),
          std::abs(tof_def->torso_height_m - tof_ref->torso_height_m)};
}

TEST(DropConvergence, FrictionlessDropConvergesUnderStepRefinement) {
  // Without friction the drop is a smooth function of the initial state, so the errors show
  // the methods' orders.
  const TofErrors e =
      DropTofErrors(LoadModel({"ground.static_friction=0", "ground.kinetic_friction=0"}));
  EXPECT_GT(e.euler_50us / e.euler_100us, kFirstOrderRatioMin)
      << "euler 0.1 ms " << e.euler_100us << " m, 0.05 ms " << e.euler_50us << " m";
  EXPECT_LT(e.euler_50us / e.euler_100us, kFirstOrderRatioMax)
      << "euler 0.1 ms " << e.euler_100us << " m, 0.05 ms " << e.euler_50us << " m";
  EXPECT_LT(e.default_1ms, kDefaultTofTol_m) << "default " << e.default_1ms << " m";
}

TEST(DropConvergence, NominalDropTofHeight) {
  KURMET_RELEASE_ONLY("FrictionlessDropConvergesUnderStepRefinement");
  // Sec. 2.5.2's drop with Table A.10's friction: the production integrator within 0.5 mm;
  // explicit Euler at the thesis' 0.1 ms and at 0.05 ms within its own truncation error (as
  // measured on the frictionless drop, where it converges cleanly) plus the friction scatter.
  const TofErrors e = DropTofErrors(LoadModel());
  const TofErrors smooth =
      DropTofErrors(LoadModel({"ground.static_friction=0", "ground.kinetic_friction=0"}));
  EXPECT_LT(e.default_1ms, kDefaultTofTol_m) << "default " << e.default_1ms << " m";
  EXPECT_LT(e.euler_100us, smooth.euler_100us + kFrictionScatter_m)
      << "euler 0.1 ms " << e.euler_100us << " m (frictionless " << smooth.euler_100us << " m)";
  EXPECT_LT(e.euler_50us, smooth.euler_50us + kFrictionScatter_m)
      << "euler 0.05 ms " << e.euler_50us << " m (frictionless " << smooth.euler_50us << " m)";
}

TEST(DropConvergence, TofHeightIsPredictable) {
  const auto model = LoadModel();
  const auto base = FirstTof(Drop(model, NamedIntegrator("default"), 0.60));
  ASSERT_TRUE(base);
  for (double dh : {1e-7, 1e-6, 3e-6, 1e-5}) {
    const auto other = FirstTof(Drop(model, NamedIntegrator("default"), 0.60 + dh));
    ASSERT_TRUE(other);
    EXPECT_LT(std::abs(other->torso_height_m - base->torso_height_m), kPredictabilityTol_m)
        << "dh " << dh;
  }
}

TEST(Determinism, IdenticalDropsGiveBitIdenticalEvents) {
  KURMET_RELEASE_ONLY("every drop test");
  const auto model = LoadModel();
  for (const std::string name : {"default", "reference"}) {
    const DropResult a = Drop(model, NamedIntegrator(name));
    const DropResult b = Drop(model, NamedIntegrator(name));
    ASSERT_TRUE(a.ok && b.ok);
    ASSERT_EQ(a.events.size(), b.events.size()) << name;
    ASSERT_FALSE(a.events.empty());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].kind, b.events[i].kind) << name << " " << i;
      EXPECT_EQ(a.events[i].t_s, b.events[i].t_s) << name << " " << i;
      EXPECT_EQ(a.events[i].torso_height_m, b.events[i].torso_height_m) << name << " " << i;
    }
    EXPECT_EQ(a.settled_torso_height_m, b.settled_torso_height_m) << name;
    EXPECT_EQ(a.integrator_stats.rhs_evaluations, b.integrator_stats.rhs_evaluations) << name;
  }
}

TEST(Determinism, InterleavedSimulatorsDoNotShareState) {
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(
      *model, StartPose{0.6, -10 * std::numbers::pi / 180, 10 * std::numbers::pi / 180});
  PlantSimulator a(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  PlantSimulator b(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  PlantSimulator solo(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  for (int k = 0; k < 400; ++k) {
    ASSERT_TRUE(a.Tick(pose.motor_setpoints_rad).ok());
    ASSERT_TRUE(b.Tick(pose.motor_setpoints_rad).ok());
  }
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(solo.Tick(pose.motor_setpoints_rad).ok());
  for (int i = 0; i < kNumStates; ++i) {
    EXPECT_EQ(a.state()[i], b.state()[i]) << i;
    EXPECT_EQ(a.state()[i], solo.state()[i]) << i;
  }
}

}  // namespace
}  // namespace kurmet::plant
