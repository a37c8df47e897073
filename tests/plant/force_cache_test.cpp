// The force cache (plant/force_cache.hpp): every access returns what a fresh evaluation of the
// same state, discrete state and input gives; a change recomputes only what depends on it;
// reading the simulator's evaluation neither costs a recomputation after a tick nor changes
// the trajectory.
#include "plant/force_cache.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plant/held_pose.hpp"
#include "plant/plant_sample.hpp"
#include "plant/plant_simulator.hpp"
#include "plant/simulated_robot.hpp"
#include "tests/plant/plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::LoadModel;

// The cache's evaluation shares its incremental sines and cosines with earlier evaluations,
// a fresh workspace starts from libm: the two agree to a few ulps (forces of O(100 N),
// accelerations of O(1000 rad/s^2)).
constexpr double kForceTol = 1e-9;
constexpr double kAccelerationTol = 1e-7;

void ExpectSameForces(const PlantModel& model, const PlantEvaluation& cached,
                      const PlantEvaluation& fresh) {
  for (int a = 0; a < kNumActuators; ++a) {
    EXPECT_NEAR(cached.usea[a].link_torque_nm, fresh.usea[a].link_torque_nm, kForceTol) << a;
    EXPECT_NEAR(cached.gearbox_torque_nm[a], fresh.gearbox_torque_nm[a], kForceTol) << a;
    EXPECT_NEAR(cached.armature_current_a[a], fresh.armature_current_a[a], kForceTol) << a;
    EXPECT_NEAR(cached.motor_acceleration_rad_s2[a], fresh.motor_acceleration_rad_s2[a],
                kAccelerationTol)
        << a;
  }
  for (int c = 0; c < model.num_contact_points; ++c) {
    EXPECT_NEAR((cached.contact[c].force_W_n - fresh.contact[c].force_W_n).norm(), 0.0, kForceTol)
        << "point " << c;
    EXPECT_NEAR(cached.kinematics.p_W_point[c].z(), fresh.kinematics.p_W_point[c].z(), 1e-12);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR((cached.foot_force_W_n[leg] - fresh.foot_force_W_n[leg]).norm(), 0.0, kForceTol);
  }
  EXPECT_NEAR((cached.generalized_force - fresh.generalized_force).norm(), 0.0, kForceTol);
}

/// A simulator 200 ms into the nominal drop (both feet on the ground, some points sliding).
struct Stance {
  std::shared_ptr<const PlantModel> model = LoadModel();
  HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  PlantSimulator sim{model, NamedIntegrator("default"), pose.state, InitialHybridState(*model)};
  Stance() {
    for (int k = 0; k < 200; ++k) EXPECT_TRUE(sim.Tick(pose.motor_setpoints_rad).ok());
  }
};

TEST(ForceCache, EveryAccessGivesWhatAFreshEvaluationGives) {
  Stance s;
  const PlantModel& m = *s.model;
  ForceCache cache(m, s.sim.hybrid());
  PlantInput input;
  input.commanded_current_a = {3.0, -2.0, 1.5, -0.5};
  cache.SetInput(input);
  const StateVector y = s.sim.state();
  PlantEvaluation fresh;

  EvaluatePlant(m, cache.hybrid(), input, y, fresh);
  ExpectSameForces(m, cache.Forces(y), fresh);
  EXPECT_NEAR((cache.Accelerations(y).joint_acceleration - fresh.joint_acceleration).norm(), 0.0,
              kAccelerationTol);

  // A new input: the motor terms follow.
  input.commanded_current_a = {-4.0, 4.0, 0.0, 8.0};
  cache.SetInput(input);
  EvaluatePlant(m, cache.hybrid(), input, y, fresh);
  ExpectSameForces(m, cache.Forces(y), fresh);

  // A grounded point's new slip direction (or a stick -> slip change): the contact forces.
  int grounded = -1;
  for (int c = 0; c < m.num_contact_points && grounded < 0; ++c) {
    if (cache.hybrid().contact[c].mode != ContactMode::kAir) grounded = c;
  }
  ASSERT_GE(grounded, 0);
  ContactPointState slide;
  slide.mode = ContactMode::kSlip;
  slide.slip_direction = Eigen::Vector2d(0.6, -0.8);
  EXPECT_TRUE(cache.SetContactPoint(grounded, slide));
  EXPECT_FALSE(cache.SetContactPoint(grounded, slide));  // no change the second time
  EvaluatePlant(m, cache.hybrid(), input, y, fresh);
  ExpectSameForces(m, cache.Forces(y), fresh);
  EXPECT_NEAR((cache.Accelerations(y).joint_acceleration - fresh.joint_acceleration).norm(), 0.0,
              kAccelerationTol);

  // A point in the air touching down: everything, and the grounded list follows.
  int airborne = -1;
  for (int c = 0; c < m.num_contact_points && airborne < 0; ++c) {
    if (cache.hybrid().contact[c].mode == ContactMode::kAir) airborne = c;
  }
  ASSERT_GE(airborne, 0);
  const int grounded_before = cache.grounded().leg_begin[kNumLegs];
  cache.SetContactPoint(airborne, Touchdown(cache.Forces(y).kinematics.p_W_point[airborne]));
  EXPECT_EQ(cache.grounded().leg_begin[kNumLegs], grounded_before + 1);
  EvaluatePlant(m, cache.hybrid(), input, y, fresh);
  ExpectSameForces(m, cache.Forces(y), fresh);

  // Only the grounded points, then all of them at the same state: the others are filled in.
  StateVector y2 = y;
  JointRate(y2, kRightKnee) += 0.1;
  cache.Forces(y2, FootPoints::kGrounded);
  EvaluatePlant(m, cache.hybrid(), input, y2, fresh);
  ExpectSameForces(m, cache.Forces(y2, FootPoints::kAll), fresh);

  // A joint lock changes the accelerations only.
  cache.SetJointLocked(kRightKnee, true);
  HybridState locked = cache.hybrid();
  EvaluatePlant(m, locked, input, y2, fresh);
  EXPECT_EQ(cache.Accelerations(y2).joint_acceleration[kRightKnee], 0.0);
  EXPECT_NEAR((cache.Accelerations(y2).joint_acceleration - fresh.joint_acceleration).norm(), 0.0,
              kAccelerationTol);
}

TEST(ForceCache, AChangeRecomputesOnlyWhatDependsOnIt) {
  Stance s;
  const PlantModel& m = *s.model;
  ForceCache cache(m, s.sim.hybrid());
  const StateVector y = s.sim.state();
  const auto counts = [&] { return cache.stats(); };

  cache.Accelerations(y);
  ForceCacheStats before = counts();
  cache.Forces(y);
  cache.Forces(y, FootPoints::kGrounded);
  cache.Accelerations(y);
  EXPECT_EQ(counts().force_evaluations, before.force_evaluations);
  EXPECT_EQ(counts().acceleration_evaluations, before.acceleration_evaluations);

  PlantInput input;
  input.commanded_current_a = {1, 2, 3, 4};
  cache.SetInput(input);
  cache.Accelerations(y);
  EXPECT_EQ(counts().force_evaluations, before.force_evaluations);
  EXPECT_EQ(counts().motor_term_updates, before.motor_term_updates + 1);
  EXPECT_EQ(counts().acceleration_evaluations, before.acceleration_evaluations);
  cache.SetInput(input);  // the same input again
  cache.Forces(y);
  EXPECT_EQ(counts().motor_term_updates, before.motor_term_updates + 1);

  before = counts();
  int grounded = 0;
  while (cache.hybrid().contact[grounded].mode == ContactMode::kAir) ++grounded;
  ContactPointState turned = cache.hybrid().contact[grounded];
  turned.mode = ContactMode::kSlip;
  turned.slip_direction = Eigen::Vector2d(0, 1);
  cache.SetContactPoint(grounded, turned);
  cache.Accelerations(y);
  EXPECT_EQ(counts().force_evaluations, before.force_evaluations);
  EXPECT_EQ(counts().contact_force_updates, before.contact_force_updates + 1);
  EXPECT_EQ(counts().acceleration_evaluations, before.acceleration_evaluations + 1);

  before = counts();
  cache.SetContactPoint(grounded, ContactPointState{});  // lifted off
  cache.Forces(y);
  EXPECT_EQ(counts().force_evaluations, before.force_evaluations + 1);
}

TEST(ForceCache, ReadingAfterATickRecomputesNothing) {
  Stance s;
  SimulatedRobot robot(s.model, NamedIntegrator("default"), s.pose.state,
                       InitialHybridState(*s.model));
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(robot.Write(MotorCommand{s.pose.motor_setpoints_rad}).ok);
    const ForceCacheStats before = robot.simulator().force_cache_stats();
    robot.Read();
    SamplePlant(robot.simulator());
    robot.simulator().Energy();
    const ForceCacheStats& after = robot.simulator().force_cache_stats();
    EXPECT_EQ(after.force_evaluations, before.force_evaluations) << "tick " << k;
    EXPECT_EQ(after.motor_term_updates, before.motor_term_updates) << "tick " << k;
    EXPECT_EQ(after.contact_force_updates, before.contact_force_updates) << "tick " << k;
    EXPECT_EQ(after.acceleration_evaluations, before.acceleration_evaluations) << "tick " << k;
  }
}

TEST(ForceCache, ReadingDoesNotChangeTheTrajectory) {
  const auto model = LoadModel();
  const HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -10 * M_PI / 180, 10 * M_PI / 180});
  PlantSimulator read(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  PlantSimulator unread(model, NamedIntegrator("default"), pose.state, InitialHybridState(*model));
  for (int k = 0; k < 600; ++k) {  // the fall, the touchdown and the stance
    read.EvalAccelerations();
    SamplePlant(read);
    read.Energy();
    ASSERT_TRUE(read.Tick(pose.motor_setpoints_rad).ok());
    ASSERT_TRUE(unread.Tick(pose.motor_setpoints_rad).ok());
  }
  for (int i = 0; i < kNumStates; ++i) EXPECT_EQ(read.state()[i], unread.state()[i]) << i;
  EXPECT_EQ(SamplePlant(read).mechanical_energy_j, SamplePlant(unread).mechanical_energy_j);
}

}  // namespace
}  // namespace kurmet::plant
