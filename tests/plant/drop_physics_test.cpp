// The drop test of Sec. 2.5.2 held to the thesis' own tuning guidelines, each against a value
// worked out by hand (the standing-robot bookkeeping of plant_test_support.hpp), never by the
// simulator:
//  - the held pose: the motor setpoints that hold the legs at theta_t = -10 deg and
//    theta_s = 10 deg follow from the legs' weight and the pretensioned USEA (Eq. 2.9-2.10);
//  - "the pretensioning torque (tau_p) roughly decides the static deflection between the link
//    and the motor after KURMET settles on the ground": the settled stance is the minimum of
//    the hand potential energy;
//  - "the natural frequency of the system is almost solely determined by the spring constant
//    (K_s) in the USEA, and the ground normal contact spring constant has little effect": the
//    stance bounce about that equilibrium against the hand's linearised model;
//  - "decreasing the ground friction coefficients will increase the TOF height".
// The held pose, the settled stance and the bounce drive the simulator tick by tick
// (PlantSimulator::Tick with the held setpoints); the friction checks run the drop through the
// one runner and take its flights from the ground truth's events.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "drop_run.hpp"
#include "plant/held_pose.hpp"
#include "plant/plant_simulator.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::Num;

using test::HandDirection;
using test::HandHeldPose;
using test::HandHold;
using test::HandStance;
using test::HandStanceModes;
using test::HandStanceVector;
using test::HermiteZeroCrossing;
using test::Join;
using test::LoadModel;
using test::NoDissipation;

// Sec. 2.5.2: "hold KURMET's torso at a nominal height of 60 cm ... theta_t = -10 deg and
// theta_s = 10 deg".
constexpr double kDropHeight_m = 0.60;
constexpr double kThigh_rad = -10.0 * std::numbers::pi / 180.0;
constexpr double kShank_rad = 10.0 * std::numbers::pi / 180.0;

// Held pose: the hand's gravity torques are central differences good to ~1e-9 N m, which
// moves a motor by ~4e-10 rad; a hundred times that (one encoder count is 3e-3 rad).
constexpr double kHeldMotorTol_rad = 1e-8;
// The same torques as the simulator's USEAs carry them: the hand's 1e-9 N m, x100.
constexpr double kHeldTorqueTol_nm = 1e-7;

// Settled stance. Frictionless ground makes the stance a minimum of the potential energy (with
// friction the sticking feet keep whatever sideways force the last slide left, ~10 N, and the
// pose depends on the history). Frictionless, though, little damps the stance: the bounce
// rings for a minute on the gearbox and position loop alone, and the feet's sliding modes on
// Table A.10's 250 N s/m ground dampers. A boom bearing damper (a modelling choice, 0 in the
// nominal file) of 300 N m s/rad gives the bounce a damping ratio of ~0.1 and 1000 N s/m of
// ground damping settles the sliding: the drop is at rest within 20 s. No damper moves a static
// equilibrium.
const std::vector<std::string> kSettleFixture = {
    "ground.static_friction=0", "ground.kinetic_friction=0", "ground.normal_damping_n_s_m=1000",
    "boom.pitch_damping_nm_s_rad=300"};
constexpr long kSettleTicks = 30000;  // 30 s
// The settled pose: the position loop hunting +-1 encoder count (2.5e-5 rad at the link)
// through the gearbox's direction-dependent efficiency leaves the links within 6e-5 rad of the
// minimum (measured); x3.
constexpr double kSettledAngleTol_rad = 2e-4;
// The legs' folding reaches the boom scaled by 2 l sin(theta) / r = 0.06 (0.25 m links at
// 0.27 rad, r = 2.2 m): that tolerance at the links is 1.2e-5 rad, 0.03 mm of torso height.
constexpr double kSettledElevationTol_rad = 0.06 * kSettledAngleTol_rad;
// The hand's equilibrium: Newton stops on the finite-difference gradient's own error (~1e-6
// N m); a residual torque of 1e-4 N m would move a link by 1e-4 / 30 = 3e-6 rad.
constexpr double kEquilibriumResidual_nm = 1e-4;

// Stance bounce: a 0.5 mm torso amplitude keeps the linearised model exact to ~1e-4 (the
// period's shift grows as the amplitude squared: 3e-4 at 1 mm, 1e-3 at 2 mm, measured).
constexpr double kBounceAmplitude_m = 0.5e-3;
// Neglected by the hand model: that amplitude (<1e-4), the encoder quantisation of the position
// loop (+-1 count against the spring's ~5 mrad swing, averaged over five periods: ~1e-4), the
// motors' own dynamics (their loop closes at ~265 rad/s, 20 times the bounce: ~1e-5), RK4 at
// 1 ms (~1e-7): a relative 1e-3 on the period bounds them with room to spare.
constexpr double kBouncePeriodRelTol = 1e-3;
// The bounce moves a foot point by <0.06 mm (load change 0.02 mm, rolling 0.04 mm); the points
// must stay on their side of the surface for the contact stiffness to stay linear.
constexpr double kContactClearance_m = 0.2e-3;
constexpr long kBounceTicks = 3000;  // ~6 periods

// Friction: a step of the test (mu_k halved or doubled around Table A.10's) moves the TOF
// height by 12 to 24 mm by the hand estimate in TofHeightFallsAsGroundFrictionRises; it must
// move it by at least 2 mm,
// four times the default integrator's TOF accuracy (0.5 mm, drop_convergence_test.cpp) and
// twenty times the TOF's scatter under friction.
constexpr double kMinTofStep_m = 2e-3;

// Sliding feet (FeetSlideThroughTheStanceAgainstKineticFriction). A foot counts as loaded above
// 20 N (a quarter of its share of the weight): below, it is touching down or lifting off.
constexpr double kLoadedFoot_n = 20.0;
// A foot slides when its points move at more than 3 cm/s: the kinematic slide averages 14 cm/s,
// and a sticking foot moves only as its anchor springs stretch (the stance's sideways force
// changes by ~600 N/s on 52 kN/m of springs: ~1 cm/s).
constexpr double kSlidingSpeed_m_s = 0.03;
// The effective friction coefficient: the feet strike with some points sticking (up to mu_s
// for the first ~3 ms, +0.7 % on the sum, measured) and a rolling foot's points slide in
// slightly different directions (their forces add to less than mu_k f_n): 3 %.
constexpr double kFrictionCoefficientTol = 0.03;
// The share of the stance the feet slide: all but the reversal at the bottom of the stance
// and the strike (90 %, measured); at least half.
constexpr double kSlidingShare = 0.5;

/// The state of the simulator for the hand stance coordinates x, at rest, each motor where its
/// position loop holds it (HandStance::MotorAngle).
StateVector StanceState(const HandStance& stance, const HandStanceVector& x) {
  StateVector y = StateVector::Zero();
  y[kBoomElevation] = x[0];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double thigh = x[1 + 2 * leg], shank = x[2 + 2 * leg];
    y[kRightHip + 2 * leg] = thigh;           // theta_h = theta_t (Eq. 2.3)
    y[kRightKnee + 2 * leg] = shank - thigh;  // theta_k = theta_s - theta_h (Eq. 2.4)
  }
  for (int a = 0; a < kNumActuators; ++a) MotorAngle(y, a) = stance.MotorAngle(x, a);
  return y;
}

/// The hand stance coordinates of a simulator state.
HandStanceVector StanceCoordinates(const StateVector& y) {
  HandStanceVector x;
  x << y[kBoomElevation], y[kRightHip], y[kRightHip] + y[kRightKnee], y[kLeftHip],
      y[kLeftHip] + y[kLeftKnee];
  return x;
}

/// USEA spring extension in the loading direction (Eq. 2.9-2.10, thesis directions) read from
/// a state: direction * (theta_m / n - theta_link).
double LoadingExtension(const PlantModel& m, const StateVector& y, int a) {
  const HandStanceVector x = StanceCoordinates(y);
  return HandDirection(a) *
         (y[state_index::kMotorAngle + a] / m.parameters.gearbox.ratio - x[1 + a]);
}

/// The stance the hand expects after the drop: the minimum of its potential with the motors at
/// the hand's held setpoints. Newton starts from the held legs with the feet 2 mm into the
/// ground; the legs then fold by ~0.1 rad on the way to the minimum.
HandStanceVector HandSettledStance(const HandStance& stance, const HandHold& hold) {
  HandStanceVector guess;
  guess << hold.elevation_rad, hold.link_rad[0], hold.link_rad[1], hold.link_rad[2],
      hold.link_rad[3];
  // Lower the boom until the lowest foot point is 2 mm into the ground.
  const auto lowest = [&](double elevation) {
    HandStanceVector x = guess;
    x[0] = elevation;
    const auto legs = test::HandBentLegsAt(stance.p, HandStance::Links(x));
    double z = 1e9;
    for (const auto& foot : legs.foot_points_B) {
      for (const auto& pt : foot) z = std::min(z, test::HandWorld(stance.p, elevation, pt).z());
    }
    return z;
  };
  double hi = hold.elevation_rad, lo = -0.2;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (lowest(mid) > -2e-3 ? hi : lo) = mid;
  }
  guess[0] = 0.5 * (lo + hi);
  return stance.Equilibrium(guess);
}

TEST(DropPhysics, HeldPoseFollowsFromTheLegWeightAndThePretension) {
  // The legs hang from their USEAs: each link's weight torque (0.38 N m at the thigh, 0.10 N m
  // at the shank) is below the 2 N m pretension, so every spring still rests on its hardstop,
  // stretched just short of theta_p = tau_p / K_s, and each motor stands a USEA direction's
  // worth ahead of its link (thigh motors ahead, shank motors behind: Eq. 2.9-2.10).
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const HeldPose pose = MakeHeldPose(*model, StartPose{kDropHeight_m, kThigh_rad, kShank_rad});
  const HandHold hand = HandHeldPose(p, kDropHeight_m, kThigh_rad, kShank_rad);
  EXPECT_NEAR(pose.state[kBoomElevation], hand.elevation_rad, 1e-12);
  const double theta_p = p.usea.pretension_torque_nm / p.usea.spring_stiffness_nm_rad;
  for (int a = 0; a < kNumActuators; ++a) {
    ASSERT_LT(HandDirection(a) * hand.link_torque_nm[a], p.usea.pretension_torque_nm)
        << "set-up: the legs' weight should not lift the springs off their hardstops";
    EXPECT_LT(hand.extension_rad[a], theta_p) << a;
    EXPECT_NEAR(pose.state[state_index::kMotorAngle + a], hand.motor_rad[a], kHeldMotorTol_rad)
        << "actuator " << a;
    EXPECT_NEAR(pose.motor_setpoints_rad[a], hand.motor_setpoint_rad[a], kHeldMotorTol_rad)
        << "actuator " << a;
  }
  // And in the simulator, at that state, each USEA carries exactly its link's weight torque:
  // the hardstop engaged where Eq. 2.9-2.10 put it, the pose an equilibrium of the hold.
  PlantSimulator sim(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  const PlantEvaluation& e = sim.EvalForces();
  for (int a = 0; a < kNumActuators; ++a) {
    EXPECT_NEAR(e.usea[a].link_torque_nm, hand.link_torque_nm[a], kHeldTorqueTol_nm)
        << "actuator " << a;
  }
}

TEST(DropPhysics, SettledDeflectionIsSetByThePretension) {
  // Sec. 2.5.2's drop onto frictionless ground, run until it has settled. With the motors held,
  // the deflection between link and motor goes from the held pose's (the spring on its
  // pretensioned hardstop, extension ~theta_p) to the stance's (the spring alone carries the
  // stance load, extension = tau / K_s): roughly (tau - tau_p) / K_s, the thesis' guideline.
  // Expected: the minimum of the hand potential with the hand's held setpoints, for Table
  // A.7's tau_p and for a larger one.
  for (const double tau_p : {2.0, 2.5}) {
    SCOPED_TRACE("tau_p = " + Num(tau_p) + " N m");
    const auto model = LoadModel(Join(kSettleFixture, {"usea.pretension_torque_nm=" + Num(tau_p)}));
    const auto& p = model->parameters;
    const HeldPose pose = MakeHeldPose(*model, StartPose{kDropHeight_m, kThigh_rad, kShank_rad});
    PlantSimulator sim(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
    for (long k = 0; k < kSettleTicks; ++k) {
      const SimulationStatus status = sim.Tick(pose.motor_setpoints_rad);
      ASSERT_TRUE(status.ok()) << status.message;
    }

    const HandHold hold = HandHeldPose(p, kDropHeight_m, kThigh_rad, kShank_rad);
    HandStance stance{p, hold.motor_setpoint_rad};
    const HandStanceVector x = HandSettledStance(stance, hold);
    ASSERT_LT(stance.Gradient(x).cwiseAbs().maxCoeff(), kEquilibriumResidual_nm)
        << "set-up: no hand equilibrium";
    ASSERT_GT(stance.SpringRegionMargin(x), 0.0)
        << "set-up: the hand's stance potential needs every USEA past its pretension";

    const HandStanceVector settled = StanceCoordinates(sim.state());
    EXPECT_NEAR(settled[0], x[0], kSettledElevationTol_rad) << "boom elevation";
    for (int a = 0; a < kNumActuators; ++a) {
      EXPECT_NEAR(settled[1 + a], x[1 + a], kSettledAngleTol_rad) << "link angle " << a;
      const double deflection =
          LoadingExtension(*model, sim.state(), a) - LoadingExtension(*model, pose.state, a);
      const double expected = stance.Extension(x, a) - hold.extension_rad[a];
      const double rule_of_thumb =
          (HandDirection(a) * stance.LinkTorque(x, a) - tau_p) / p.usea.spring_stiffness_nm_rad;
      EXPECT_NEAR(deflection, expected, kSettledAngleTol_rad)
          << "actuator " << a << ": link-to-motor deflection (the thesis' (tau - tau_p) / K_s is "
          << rule_of_thumb << " rad)";
    }
  }
}

/// Upward zero crossings of the boom elevation about e_star, tick by tick.
std::vector<double> ElevationCrossings(PlantSimulator& sim, const std::array<double, 4>& setpoints,
                                       double e_star, long ticks) {
  std::vector<double> crossings;
  const double dt = sim.model().parameters.integration.control_period_s;
  const auto rate = [&] { return sim.state()[state_index::kJointRate + kBoomElevation]; };
  double t0 = sim.time_s(), x0 = sim.state()[kBoomElevation] - e_star, v0 = rate();
  for (long k = 0; k < ticks; ++k) {
    const SimulationStatus status = sim.Tick(setpoints);
    EXPECT_TRUE(status.ok()) << status.message;
    if (!status.ok()) return {};
    const double x1 = sim.state()[kBoomElevation] - e_star, v1 = rate();
    if (x0 < 0.0 && x1 >= 0.0) crossings.push_back(HermiteZeroCrossing(t0, dt, x0, v0, x1, v1));
    t0 = sim.time_s();
    x0 = x1;
    v0 = v1;
  }
  return crossings;
}

/// The stance bounce of the drop's settled robot: its period in the simulator, started on the
/// hand's bounce mode, and the hand's period.
struct Bounce {
  double period_s = NAN, hand_period_s = NAN;
};

Bounce MeasureBounce(const std::vector<std::string>& overrides) {
  // Dissipation off, so that the period is the undamped one the hand computes; the boom yaw
  // held (frictionless, nothing else holds it, and it would only add a zero-frequency mode).
  const auto model = LoadModel(Join(NoDissipation(), overrides));
  const auto& p = model->parameters;
  const HandHold hold = HandHeldPose(p, kDropHeight_m, kThigh_rad, kShank_rad);
  HandStance stance{p, hold.motor_setpoint_rad};
  const HandStanceVector x = HandSettledStance(stance, hold);
  Bounce b;
  const test::HandModes modes = HandStanceModes(stance, x);
  const double residual = stance.Gradient(x).cwiseAbs().maxCoeff();
  EXPECT_LT(residual, kEquilibriumResidual_nm) << "set-up: no hand equilibrium";
  EXPECT_GT(stance.SpringRegionMargin(x), 0.0) << "set-up: every USEA past its pretension";
  EXPECT_GT(stance.ContactClearance(x), kContactClearance_m)
      << "set-up: a foot point sits at the surface; the contact stiffness would switch";
  // The bounce is the lowest mode: both legs fold together and the torso moves with them (the
  // boom pitch holds ~60 % of its kinetic energy). Next come the feet sliding fore and aft
  // (18 and 21 rad/s) and the links on the ground springs (200 rad/s).
  EXPECT_GT(modes.pitch_energy_fraction[0], 0.25) << "set-up: the lowest mode is not the bounce";
  if (!(residual < kEquilibriumResidual_nm && stance.SpringRegionMargin(x) > 0.0 &&
        stance.ContactClearance(x) > kContactClearance_m &&
        modes.pitch_energy_fraction[0] > 0.25)) {
    return b;
  }
  b.hand_period_s = 2.0 * std::numbers::pi / modes.angular_frequency_rad_s[0];

  HandStanceVector shape = modes.shapes.col(0);
  shape *= kBounceAmplitude_m / model->torso_centre_radius_m / shape[0];
  HybridState hybrid = InitialHybridState(*model);
  hybrid.joint_locked[kBoomYaw] = true;
  PlantSimulator sim(model, NamedIntegrator("default"), StanceState(stance, x + shape), hybrid);
  const std::vector<double> crossings =
      ElevationCrossings(sim, hold.motor_setpoint_rad, x[0], kBounceTicks);
  EXPECT_GE(crossings.size(), 4u) << "set-up: the torso should bounce";
  if (crossings.size() < 2) return b;
  b.period_s = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  return b;
}

TEST(DropPhysics, StanceBounceFrequencyIsSetByTheUseaSprings) {
  // The robot standing after the drop, its motors held, bounces on its legs: the "KURMET spring"
  // of Sec. 2.5.2 (the robot's mass on the USEA springs, in series with the much stiffer
  // ground). The thesis reads its frequency off the interval between two TOFs; that interval is
  // no linear quantity (the first stance folds the legs by 0.7 rad, and a flight is a boom
  // pendulum), so this checks the small-amplitude bounce about the settled stance instead.
  //
  // By hand, in the stance coordinates [boom elevation, four link angles]: the stiffness matrix
  // is the Hessian of the potential (plant_test_support.hpp HandStance: gravity, the USEA springs
  // in series with the position loop, the eleven-point ground springs of each foot) and the mass
  // matrix that of the kinetic energy of the six bodies; the bounce is their lowest mode, 12.2
  // rad/s (1.94 Hz). The one-line estimate "K_s through the leg Jacobian, in series with the
  // ground, under I_pitch / r^2" gives 19.9 rad/s: it misses that the bent legs carry the robot's
  // weight W, which softens each joint by W l cos(theta) = 19 of its 30 N m/rad.
  struct Case {
    const char* name;
    std::vector<std::string> overrides;
  };
  const std::vector<Case> cases = {{"Table A.7 and A.10", {}},
                                   {"K_s x 1.2", {"usea.spring_stiffness_nm_rad=36"}},
                                   {"K_g,n / 2", {"ground.normal_stiffness_n_m=8750"}}};
  std::vector<Bounce> bounces;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Bounce b = MeasureBounce(c.overrides);
    EXPECT_NEAR(b.period_s, b.hand_period_s, kBouncePeriodRelTol * b.hand_period_s);
    bounces.push_back(b);
  }
  // The guideline itself, on the simulator: 20 % more K_s raises the bounce frequency by more
  // than the 9.5 % of a spring alone (the weight's softening takes a fixed part off the joint
  // stiffness, so what is left grows faster than K_s); halving the ground's stiffness, in series
  // with the legs and over ten times stiffer, changes it by under 2 %.
  const double ks_ratio = bounces[0].period_s / bounces[1].period_s;
  const double ground_ratio = bounces[0].period_s / bounces[2].period_s;
  EXPECT_GT(ks_ratio, std::sqrt(1.2)) << "f(1.2 K_s) / f(K_s)";
  EXPECT_NEAR(ground_ratio, 1.0, 0.02) << "f(K_g,n / 2) / f(K_g,n)";
}

/// The flights of a drop after its first touchdown, each with its TOF height: the drop run
/// through the one runner, its TOF events detected from the ground truth (one per flight, the
/// apex of the true torso height).
struct DropFlights {
  std::vector<double> tof_height_m;
};

DropFlights RunDropFlights(const std::shared_ptr<const PlantModel>& model, double duration_s) {
  control::DropSpec spec;
  spec.torso_height_m = kDropHeight_m;
  spec.thigh_deg = kThigh_rad * 180.0 / std::numbers::pi;
  spec.shank_deg = kShank_rad * 180.0 / std::numbers::pi;
  spec.duration_s = duration_s;
  const test::TrueDrop drop = test::RunTrueDrop(model, spec, NamedIntegrator("default"));
  EXPECT_TRUE(drop.ok) << drop.message;
  DropFlights flights;
  bool touched = false;
  for (const control::HopEvent& e : drop.events) {
    touched |= e.kind == control::HopEvent::Kind::kTouchdown;
    if (touched && e.kind == control::HopEvent::Kind::kTof) {
      flights.tof_height_m.push_back(e.torso_height_m);
    }
  }
  return flights;
}

TEST(DropPhysics, TofHeightFallsAsGroundFrictionRises) {
  // Why (Sec. 2.5.2): the boom keeps the hips on a sphere about its pivot and the legs fold in
  // planes across the boom, so a leg cannot lengthen along the boom. A foot on the ground sits
  // at x = r cos(e) + L sin(e) from the pivot (r the hip's radius, L the leg's height below the
  // boom, e the elevation): from touchdown (e = -0.004, L = 0.49 m) to the deepest stance
  // (e = -0.07, L = 0.35 m, both read off the nominal drop) it must slide 2.7 cm inwards, and
  // back out on the way up, whatever the friction. Sliding costs mu_k F_n per metre: with
  // ~110 N on each foot, ~12 J per unit of mu_k over both feet and the stance, and 1 J at the
  // TOF is 6.5 mm of torso height (1 / (M g x_c / R) = 1 / 153 N). Halving mu_k from 0.3 should
  // so raise the TOF by ~12 mm, doubling it lower the TOF by ~24 mm (somewhat less, as the
  // friction's moment about the pivot also makes the stance shallower and the slide shorter).
  // And "the whole system will take longer to settle down": more flights on less friction.
  struct Friction {
    double mu_s, mu_k;
  };
  const std::vector<Friction> levels = {{0.2, 0.15}, {0.4, 0.3}, {0.8, 0.6}};  // /2, A.10, x2
  std::vector<DropFlights> drops;
  for (const Friction& f : levels) {
    const auto model = LoadModel(
        {"ground.static_friction=" + Num(f.mu_s), "ground.kinetic_friction=" + Num(f.mu_k)});
    drops.push_back(RunDropFlights(model, 3.0));
    ASSERT_FALSE(drops.back().tof_height_m.empty()) << "mu_k " << f.mu_k << ": no flight";
  }
  for (std::size_t i = 0; i + 1 < levels.size(); ++i) {
    EXPECT_GT(drops[i].tof_height_m.front() - drops[i + 1].tof_height_m.front(), kMinTofStep_m)
        << "TOF height " << drops[i].tof_height_m.front() << " m at mu_k " << levels[i].mu_k << ", "
        << drops[i + 1].tof_height_m.front() << " m at mu_k " << levels[i + 1].mu_k;
    EXPECT_GE(drops[i].tof_height_m.size(), drops[i + 1].tof_height_m.size())
        << "flights at mu_k " << levels[i].mu_k << " and " << levels[i + 1].mu_k;
  }
  EXPECT_GT(drops.front().tof_height_m.size(), drops.back().tof_height_m.size())
      << "halving the friction should add a flight (three or four on slippery ground)";
}

TEST(DropPhysics, FeetSlideThroughTheStanceAgainstKineticFriction) {
  // Sec. 2.5.2's own check: "the feet are always sliding on the ground, no matter how large the
  // ground friction coefficients are set ... the tangential contact force (f_t) is equal to the
  // normal contact force multiplied by the kinetic coefficient (mu_k f_n), which indicates
  // sliding". The slide is kinematic (TofHeightFallsAsGroundFrictionRises: 2.7 cm in and out
  // per stance, ~14 cm/s on average); a foot can stick only where that slide reverses, at the
  // bottom of the stance, and as its points strike at touchdown. So through most of the first
  // stance each loaded foot slides, the ground's sideways force never pushes a slide along, and
  // the power it takes from the slide is mu_k f_n |v| (Table A.10's mu_k): the effective
  // friction coefficient sum(-f_t . v) / sum(f_n |v|) over the sliding is mu_k.
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const HeldPose pose = MakeHeldPose(*model, StartPose{kDropHeight_m, kThigh_rad, kShank_rad});
  PlantSimulator sim(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  const int per_foot = p.foot.contact_points;
  bool touched = false;
  int stance_ticks = 0, sliding_ticks = 0;
  double friction_power_w = 0, normal_power_w = 0;
  for (int k = 0; k < 1000; ++k) {
    const SimulationStatus status = sim.Tick(pose.motor_setpoints_rad);
    ASSERT_TRUE(status.ok()) << status.message;
    const PlantEvaluation& e = sim.EvalForces();
    bool ground = false;
    for (const auto& c : sim.hybrid().contact) ground |= c.mode != ContactMode::kAir;
    if (!ground && touched) break;  // lift-off: the first stance is over
    if (!ground) continue;
    touched = true;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d f = e.foot_force_W_n[leg];
      if (f.z() < kLoadedFoot_n) continue;  // touching down or lifting off
      ++stance_ticks;
      // The foot's slide: the mean horizontal velocity of its points on the ground.
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      int on_ground = 0;
      for (int c = leg * per_foot; c < (leg + 1) * per_foot; ++c) {
        if (sim.hybrid().contact[c].mode == ContactMode::kAir) continue;
        v += e.kinematics.v_W_point[c].head<2>();
        ++on_ground;
      }
      v /= on_ground;
      if (v.norm() < kSlidingSpeed_m_s) continue;
      ++sliding_ticks;
      const double power_w = f.head<2>().dot(v);
      EXPECT_LT(power_w, 0.0) << "leg " << leg << " at " << sim.time_s()
                              << " s: the ground's sideways force pushes the slide along";
      friction_power_w -= power_w;
      normal_power_w += f.z() * v.norm();
    }
  }
  ASSERT_GT(stance_ticks, 100) << "set-up: no stance";
  EXPECT_GT(sliding_ticks, kSlidingShare * stance_ticks)
      << sliding_ticks << " of " << stance_ticks << " foot-ticks of the stance slide";
  EXPECT_NEAR(friction_power_w / normal_power_w, p.ground.kinetic_friction,
              kFrictionCoefficientTol * p.ground.kinetic_friction)
      << "the sliding feet's effective friction coefficient";
}

}  // namespace
}  // namespace kurmet::plant
