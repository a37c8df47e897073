// T2 and T11 (physics.md §5): with every dissipative element off the plant conserves energy,
// and in flight the angular momentum about the vertical (yaw) axis is conserved while the legs
// move, because nothing outside the robot exerts a yaw torque.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::HandLockedRobot;
using test::HandWorld;
using test::kEnergyDriftRel;
using test::LoadModel;
using test::NoDissipation;
using test::RestState;

// Tightening rtol from 1e-7 to 1e-10 must cut the drift at least this much (it is ~ tol).
constexpr double kDriftShrinkFactor = 10.0;
// Angular momentum about the yaw axis, relative: ten times the reference rtol (1e-10) over
// smooth flight (no contact events).
constexpr double kMomentumDriftRel = 1e-9;

IntegratorSettings ReferenceWithTolerance(double rtol) {
  IntegratorSettings s = NamedIntegrator("reference");
  s.relative_tolerance = rtol;
  s.absolute_tolerance = rtol * 1e-2;
  return s;
}

struct DriftResult {
  double max_drift_j = 0;
  int contact_phases = 0;  // ticks at which some foot point changed air <-> ground
  bool ok = true;
};

/// Runs the simulator with zero currents and records the largest |E(t) - E(0)|.
DriftResult RunAndMeasureDrift(PlantSimulator& sim, int ticks) {
  DriftResult r;
  const double e0 = sim.Energy().total_j();
  bool was_on_ground = false;
  for (int k = 0; k < ticks; ++k) {
    if (!sim.TickWithCurrents({0, 0, 0, 0}).ok()) {
      r.ok = false;
      return r;
    }
    r.max_drift_j = std::max(r.max_drift_j, std::abs(sim.Energy().total_j() - e0));
    bool on_ground = false;
    for (const auto& c : sim.hybrid().contact) on_ground |= c.mode != ContactMode::kAir;
    if (on_ground != was_on_ground) ++r.contact_phases;
    was_on_ground = on_ground;
  }
  return r;
}

/// The locked-leg robot dropped from elevation e0 (feet 2.08 e0 up) onto a frictionless,
/// undamped ground: it bounces for ever.
DriftResult LockedLegBounce(const IntegratorSettings& integrator, double e0, int ticks) {
  const auto model = LoadModel(NoDissipation());
  HybridState h = InitialHybridState(*model);
  for (int j = kRightHip; j <= kLeftKnee; ++j) h.joint_locked[j] = true;
  PlantSimulator sim(model, integrator, RestState(*model, 0.0, e0), h);
  return RunAndMeasureDrift(sim, ticks);
}

double LockedDropEnergy(double e0) {
  const auto model = LoadModel(NoDissipation());
  const auto& p = model->parameters;
  const test::HandRigid r = HandLockedRobot(p);
  // The COM falls from e0 to level, where the feet reach the ground.
  return r.mass_kg * p.gravity_m_s2 *
         (HandWorld(p, e0, r.com_B).z() - HandWorld(p, 0.0, r.com_B).z());
}

TEST(EnergyConservation, LockedLegsBouncingOnUndampedGround) {
  const double e0 = 0.03;
  const DriftResult r = LockedLegBounce(NamedIntegrator("reference"), e0, 1500);
  ASSERT_TRUE(r.ok);
  EXPECT_GE(r.contact_phases, 4) << "set-up: the robot should bounce repeatedly";
  const double scale = LockedDropEnergy(e0);
  EXPECT_LT(r.max_drift_j, kEnergyDriftRel * scale)
      << "drift " << r.max_drift_j << " J of " << scale;
}

TEST(EnergyConservation, DriftShrinksWithTheTolerance) {
  const double e0 = 0.03;
  const DriftResult loose = LockedLegBounce(ReferenceWithTolerance(1e-7), e0, 600);
  const DriftResult tight = LockedLegBounce(ReferenceWithTolerance(1e-10), e0, 600);
  ASSERT_TRUE(loose.ok && tight.ok);
  EXPECT_LT(tight.max_drift_j * kDriftShrinkFactor, loose.max_drift_j)
      << "tight " << tight.max_drift_j << " J, loose " << loose.max_drift_j << " J";
  // And the loose drift is bounded like the tight one, scaled by its tolerance.
  EXPECT_LT(loose.max_drift_j, 1e-7 / 1e-10 * kEnergyDriftRel * LockedDropEnergy(e0))
      << "loose " << loose.max_drift_j << " J";
}

TEST(EnergyConservation, RestartingFromAReStepBeatsTheDenseOutputAtEvents) {
  // The reference restarts every event from a step integrated again to the root's time;
  // restarting from the dense output there carries the interpolant's error into the state
  // at each event (some 57 a second in this bounce: every point touches down and lifts off).
  const double e0 = 0.03;
  IntegratorSettings dense = NamedIntegrator("reference");
  ASSERT_TRUE(dense.restep_to_roots);
  dense.restep_to_roots = false;
  const DriftResult restep = LockedLegBounce(NamedIntegrator("reference"), e0, 5000);
  const DriftResult interpolated = LockedLegBounce(dense, e0, 5000);
  ASSERT_TRUE(restep.ok && interpolated.ok);
  EXPECT_GE(restep.contact_phases, 20) << "set-up: the robot should bounce many times";
  EXPECT_LT(restep.max_drift_j * 5.0, interpolated.max_drift_j)
      << "re-stepped " << restep.max_drift_j << " J, dense output " << interpolated.max_drift_j
      << " J";
  EXPECT_LT(restep.max_drift_j, 0.1 * kEnergyDriftRel * LockedDropEnergy(e0));
}

TEST(EnergyConservation, WholeRobotWithFreeMotorsSpringsAndStops) {
  // Every joint free, motors unpowered: the legs fold under gravity against the USEA springs,
  // pretensioned hardstops and joint limits, and the feet land on the ground springs.
  const auto model = LoadModel(NoDissipation());
  const HeldPose pose = MakeHeldPose(
      *model, StartPose{0.56, -10.0 * std::numbers::pi / 180.0, 10.0 * std::numbers::pi / 180.0});
  PlantSimulator sim(model, NamedIntegrator("reference"), pose.state, InitialHybridState(*model));
  const DriftResult r = RunAndMeasureDrift(sim, 700);
  ASSERT_TRUE(r.ok);
  EXPECT_GE(r.contact_phases, 1) << "set-up: the feet should reach the ground";
  // Scale: the energy exchanged by the torso falling its 6 cm to the ground.
  const double scale = 15.0 * model->parameters.gravity_m_s2 * 0.06;
  EXPECT_LT(r.max_drift_j, kEnergyDriftRel * scale) << "drift " << r.max_drift_j << " J";
}

/// Largest energy gain over one tick of the unpowered robot dropped onto the ground.
double MaxEnergyGainPerTick(const std::vector<std::string>& overrides, int ticks) {
  const auto model = LoadModel(overrides);
  const HeldPose pose = MakeHeldPose(
      *model, StartPose{0.56, -10.0 * std::numbers::pi / 180.0, 10.0 * std::numbers::pi / 180.0});
  PlantSimulator sim(model, NamedIntegrator("reference"), pose.state, InitialHybridState(*model));
  double previous = sim.Energy().total_j(), max_gain = -1e9;
  for (int k = 0; k < ticks; ++k) {
    if (!sim.TickWithCurrents({0, 0, 0, 0}).ok()) return NAN;
    const double e = sim.Energy().total_j();
    max_gain = std::max(max_gain, e - previous);
    previous = e;
  }
  return max_gain;
}

// Passivity: with zero motor current nothing supplies energy, so E(t) never rises by more than
// the reference integrator's energy error over one tick (well below 1e-6 J in the
// conservative runs above).
constexpr double kPassivityTol_J = 1e-5;

TEST(Passivity, UnpoweredRobotNeverGainsEnergy) {
  // Nominal model (all the thesis' dissipation), the legs folding onto the ground.
  const double gain = MaxEnergyGainPerTick({}, 1500);
  ASSERT_FALSE(std::isnan(gain));
  EXPECT_LT(gain, kPassivityTol_J) << "the unpowered robot gained " << gain << " J in one tick";
}

TEST(Passivity, UnpoweredRobotNeverGainsEnergyWithoutKineticFriction) {
  // The same with mu_k = 0 (sticking still possible, mu_s nominal): every other dissipative
  // element (ground, hardstop and joint-limit dampers, gearbox, motor) is passive.
  const double gain = MaxEnergyGainPerTick({"ground.kinetic_friction=0"}, 1500);
  ASSERT_FALSE(std::isnan(gain));
  EXPECT_LT(gain, kPassivityTol_J) << "the unpowered robot gained " << gain << " J in one tick";
}

/// Angular momentum about the world vertical through the pivot: p_yaw = dT/d(yaw rate), from
/// the kinetic energy (exactly quadratic, so the central difference is exact to round-off).
double YawMomentum(const PlantModel& model, const StateVector& y) {
  PlantEvaluation eval;
  const HybridState h = InitialHybridState(model);
  const double step = 1e-3;
  StateVector a = y, b = y;
  JointRate(a, kBoomYaw) += step;
  JointRate(b, kBoomYaw) -= step;
  return (CalcEnergy(model, h, a, eval).kinetic_j - CalcEnergy(model, h, b, eval).kinetic_j) /
         (2 * step);
}

TEST(AngularMomentum, YawMomentumConservedInFlightWhileTheLegsSwing) {
  const auto model = LoadModel();
  ASSERT_EQ(model->parameters.boom.yaw_damping_nm_s_rad, 0.0);
  const double n = model->parameters.gearbox.ratio;
  StateVector y = RestState(*model, 0.0, 0.2, {0.0, 0.6, 0.0, 0.6});
  JointRate(y, kBoomYaw) = 0.4;
  JointRate(y, kBoomElevation) = 0.6;
  PlantSimulator sim(model, NamedIntegrator("reference"), y, InitialHybridState(*model));
  const double L0 = YawMomentum(*model, y);
  std::array<double, kNumActuators> rest{};
  for (int a = 0; a < kNumActuators; ++a) rest[a] = y[state_index::kMotorAngle + a];
  double max_drift = 0, min_rate = 1e9, max_rate = -1e9, max_hip_swing = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = sim.time_s();
    // Legs swing at 3 Hz, the two legs in antiphase, shanks following their thighs.
    const double s = 0.3 * std::sin(2.0 * std::numbers::pi * 3.0 * t);
    const std::array<double, kNumActuators> set = {rest[0] + n * s, rest[1] + n * s,
                                                   rest[2] - n * s, rest[3] - n * s};
    ASSERT_TRUE(sim.Tick(set).ok());
    max_drift = std::max(max_drift, std::abs(YawMomentum(*model, sim.state()) - L0));
    const double rate = sim.state()[state_index::kJointRate + kBoomYaw];
    min_rate = std::min(min_rate, rate);
    max_rate = std::max(max_rate, rate);
    max_hip_swing = std::max(max_hip_swing, std::abs(sim.state()[kRightHip]));
  }
  for (const auto& c : sim.hybrid().contact)
    ASSERT_EQ(c.mode, ContactMode::kAir) << "not in flight";
  EXPECT_GT(max_hip_swing, 0.1) << "set-up: the legs should really move";
  EXPECT_GT(max_rate - min_rate, 1e-3) << "set-up: the yaw rate should change with the pose";
  EXPECT_LT(max_drift, kMomentumDriftRel * std::abs(L0)) << "L0 " << L0 << " drift " << max_drift;
}

}  // namespace
}  // namespace kurmet::plant
