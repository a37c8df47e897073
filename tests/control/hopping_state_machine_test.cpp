// Every transition of the hopping state machine (Table 3.1), driven by hand-made host
// observations, with the commanded trajectories checked against Table 3.1's targets computed
// here from Table 3.2's values (configs/control/hopping-table-3-2.yaml; n_m = 126 from
// Table A.5).
#include "control/hopping/hopping_state_machine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "control/hopping/hopping_parameters.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_dynamics.hpp"

namespace kurmet::control {
namespace {

constexpr double kPeriod = 0.001;
constexpr double kGear = 126.0;  // Table A.5

class StateMachineTest : public ::testing::Test {
 protected:
  StateMachineTest()
      : model_(plant::LoadPlantModel(plant::DefaultPlantConfigPath())),
        params_(LoadHoppingParameters(plant::FindConfigFile(kTable32HoppingConfigFile))),
        machine_(
            std::make_unique<HoppingStateMachine>(params_.state_machine, params_.safety, model_)) {}

  // The machine with other values of the state machine (the safety limits Table 3.2's file's).
  void Rebuild(const StateMachineParameters& parameters) {
    machine_ = std::make_unique<HoppingStateMachine>(parameters, params_.safety, model_);
  }

  void StartAt(double height_m, double velocity_m_s, const ThighShank& pose) {
    plant::MotorCommand hold;
    for (int a = 0; a < plant::kNumMotors; ++a) {
      hold.motor_setpoint_rad[a] = kGear * (a % 2 == 0 ? pose.thigh : pose.shank);
    }
    machine_->Start(hold, kPeriod, height_m, velocity_m_s);
    machine_->SetThrust({60.0, 50.0});
    obs_ = Observation{};
    obs_.torso.height_m = height_m;
    obs_.sensors.boom_pitch_rad = std::numbers::pi / 2;
    SetLinks(pose.thigh, pose.shank);
    SetMotors(pose.thigh, pose.shank);
  }
  // Link angles of both legs (thigh, shank absolute, as the potentiometers give hip, knee).
  void SetLinks(double thigh, double shank) {
    for (int leg = 0; leg < 2; ++leg) {
      obs_.sensors.joint_angle_rad[2 * leg] = thigh;
      obs_.sensors.joint_angle_rad[2 * leg + 1] = shank - thigh;
    }
  }
  // Motor angles of both legs, given link side.
  void SetMotors(double thigh, double shank) {
    for (int leg = 0; leg < 2; ++leg) {
      obs_.sensors.motor_angle_rad[2 * leg] = kGear * thigh;
      obs_.sensors.motor_angle_rad[2 * leg + 1] = kGear * shank;
    }
  }
  HopTick Tick(std::optional<HopEvent::Kind> event = {}) {
    obs_.event.reset();
    if (event) obs_.event = HopEvent{*event, obs_.t_s, obs_.torso.height_m};
    HopTick tick = machine_->Update(obs_, &command_);
    obs_.t_s += kPeriod;
    return tick;
  }
  // Falls onto the ground, holds past T_hd (60 ms) and leaves it: the feet off, lift-off
  // not yet reported.
  void FallAndStance() {
    obs_.torso.vertical_velocity_m_s = -0.5;
    Tick();
    obs_.torso.feet_on_ground = true;
    Tick(HopEvent::Kind::kTouchdown);
    RunFor(0.061);
    obs_.torso.feet_on_ground = false;
  }
  // Starts held at 0.58 m in the touchdown pose, falls, touches down and runs the stance
  // 61 ms with both links of both legs deflected 0.40 rad from the virtual leg (0 here).
  void TouchDownDeflected() {
    StartAt(0.58, 0.0, {-0.26, 0.26});
    obs_.torso.vertical_velocity_m_s = -0.5;
    Tick();
    obs_.torso.feet_on_ground = true;
    Tick(HopEvent::Kind::kTouchdown);
    SetLinks(-0.40, 0.40);
    RunFor(0.061);
  }
  // The shank link alone falls below 85 % of its 0.40 rad: the shank motors leave THRUST at
  // this tick, the thigh link staying deflected.
  void LetTheShankLeaveThrust() {
    SetLinks(-0.40, 0.339);
    Tick();
    ASSERT_EQ(machine_->shank_state(), HopState::kPreLiftoff);
  }
  // The rule for a deep thrust on (straight by 45 ms, each motor closing at 13 rad/s), the lag
  // `lag_s`: touches down, measures the knee motors `gap_rad` past straight and lets the shank
  // leave THRUST.
  void LetTheShankLeaveWithAKneeGap(double gap_rad,
                                    double lag_s = kPreLiftoffThighMaxLagRange_s.max,
                                    const ThighShank& hold_s = {0.060, 0.060}) {
    StateMachineParameters p = params_.state_machine;
    p.hold_time_s = hold_s;
    p.pre_liftoff_thigh_max_lag_s = lag_s;
    p.pre_liftoff_knee_straight_by_s = 0.045;
    p.pre_liftoff_assumed_motor_rate_rad_s = 13.0;
    Rebuild(p);
    TouchDownDeflected();
    SetMotors(gap_rad / 2, -gap_rad / 2);
    LetTheShankLeaveThrust();
  }
  // The thigh thrusts for `ticks` - 1 more ticks and leaves THRUST at the next.
  void ExpectTheThighToLeaveAtTick(int ticks) {
    for (int k = 1; k < ticks; ++k) {
      Tick();
      ASSERT_EQ(machine_->thigh_state(), HopState::kThrust) << "tick " << k;
    }
    Tick();
    EXPECT_EQ(machine_->thigh_state(), HopState::kPreLiftoff);
  }
  void RunFor(double duration_s) {
    const double end = obs_.t_s + duration_s;
    while (obs_.t_s < end - 1e-9) Tick();
  }

  const plant::PlantModel model_;
  const HoppingParameters params_;
  std::unique_ptr<HoppingStateMachine> machine_;
  Observation obs_;
  plant::MotorCommand command_;
};

TEST_F(StateMachineTest, VirtualLegHeuristicAsDocumented) {
  // theta_vl = v / 0.8 * 0.12 * (1 - (h - 0.58) / 0.08), by hand.
  EXPECT_NEAR(machine_->VirtualLegAngle(0.58, 0.4), 0.06, 1e-12);
  EXPECT_NEAR(machine_->VirtualLegAngle(0.62, 0.4), 0.03, 1e-12);
  EXPECT_NEAR(machine_->VirtualLegAngle(0.58, -0.2), -0.03, 1e-12);
  EXPECT_NEAR(machine_->VirtualLegAngle(0.40, 5.0), 0.3, 1e-12);  // clamped at max_angle_rad
  const ThighShank pose = machine_->TouchdownPose(0.06);
  EXPECT_NEAR(pose.thigh, 0.06 - 0.26, 1e-12);
  EXPECT_NEAR(pose.shank, 0.06 + 0.26, 1e-12);
}

TEST_F(StateMachineTest, TheShippedMachinesVirtualLegAngleHasAGentlerHeightFactor) {
  // configs/control/hopping.yaml: theta_vl = v / 0.8 * 0.12 * (1 - (h - 0.58) / 0.6), by hand.
  Rebuild(LoadHoppingParameters(DefaultHoppingConfigPath()).state_machine);
  EXPECT_NEAR(machine_->VirtualLegAngle(0.58, 0.4), 0.06, 1e-12);
  EXPECT_NEAR(machine_->VirtualLegAngle(0.62, 0.4), 0.06 * (1 - 0.04 / 0.6), 1e-12);  // 0.056
  EXPECT_NEAR(machine_->VirtualLegAngle(0.54, -0.5), -0.075 * (1 + 0.04 / 0.6), 1e-12);
}

TEST_F(StateMachineTest, DropHoldsUntilTheTorsoFallsThenServoesToTheTouchdownPose) {
  const ThighShank start{-0.1, 0.1};
  StartAt(0.58, 0.4, start);
  obs_.torso.vertical_velocity_m_s = 0.0;
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(Tick().status.state, ControlStatus::State::kRunning);
    EXPECT_EQ(machine_->thigh_state(), HopState::kDrop);
    EXPECT_NEAR(command_.motor_setpoint_rad[0], kGear * -0.1, 1e-9);
  }
  obs_.torso.vertical_velocity_m_s = -0.01;
  Tick();
  EXPECT_EQ(machine_->thigh_state(), HopState::kPreTouchdown);
  EXPECT_EQ(machine_->shank_state(), HopState::kPreTouchdown);
  // After T_pr_td = 80 ms every motor is at Table 3.1's touchdown target for theta_vl = 0.06.
  RunFor(0.080);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kLeftThigh], kGear * (0.06 - 0.26), 1e-9);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kRightShank], kGear * (0.06 + 0.26), 1e-9);
}

TEST_F(StateMachineTest, StanceRunsHoldThrustAndPreLiftoffPerJoint) {
  const ThighShank pose{-0.26, 0.26};
  StartAt(0.58, 0.0, pose);
  obs_.torso.vertical_velocity_m_s = -0.5;
  Tick();
  RunFor(0.1);
  obs_.torso.feet_on_ground = true;
  Tick(HopEvent::Kind::kTouchdown);
  EXPECT_EQ(machine_->thigh_state(), HopState::kHold);
  const double held = command_.motor_setpoint_rad[0];
  // HOLD: the legs deflect, the motors do not move for T_hd = 60 ms.
  SetLinks(-0.40, 0.40);
  RunFor(0.058);
  EXPECT_EQ(machine_->thigh_state(), HopState::kHold);
  EXPECT_NEAR(command_.motor_setpoint_rad[0], held, 1e-9);
  RunFor(0.003);
  ASSERT_EQ(machine_->thigh_state(), HopState::kThrust);
  ASSERT_EQ(machine_->shank_state(), HopState::kThrust);
  // THRUST: from the measured motor positions, thigh +60, shank -50 motor rad in T_thr.
  RunFor(0.150);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kLeftThigh], kGear * -0.26 + 60.0, 1e-6);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kLeftShank], kGear * 0.26 - 50.0, 1e-6);
  // The maximum deflection from the virtual leg (0 here) is 0.40; the thigh link falls
  // below 85 % of it (0.34) first, and only the thigh motors leave THRUST.
  SetLinks(-0.339, 0.36);
  Tick();
  EXPECT_EQ(machine_->thigh_state(), HopState::kPreLiftoff);
  EXPECT_EQ(machine_->shank_state(), HopState::kThrust);
  SetLinks(-0.30, 0.339);
  Tick();
  EXPECT_EQ(machine_->shank_state(), HopState::kPreLiftoff);
  // PRE_LO: thigh to -theta_pr_lo n_m, shank to 2 theta_pr_lo n_m, in T_pr_lo = 50 ms.
  RunFor(0.050);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kRightThigh], -0.09 * kGear, 1e-9);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kRightShank], 0.18 * kGear, 1e-9);
}

TEST_F(StateMachineTest, TheThighLeavesThrustAtMostTheMaxLagAfterTheShank) {
  StateMachineParameters p = params_.state_machine;
  p.pre_liftoff_thigh_max_lag_s = 0.020;
  Rebuild(p);
  TouchDownDeflected();
  ASSERT_EQ(machine_->thigh_state(), HopState::kThrust);
  LetTheShankLeaveThrust();
  // The thigh's own trigger (below 0.34 rad) does not come: it leaves 20 ms after the shank.
  ExpectTheThighToLeaveAtTick(20);
  // Its PRE_LO trajectory is the p-trigger's: to -theta_pr_lo n_m in T_pr_lo = 50 ms.
  RunFor(0.050);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kLeftThigh], -0.09 * kGear, 1e-9);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kRightThigh], -0.09 * kGear, 1e-9);
}

TEST_F(StateMachineTest, AThighHeldLongerThanTheShankThrustsForTheMaxLagAfterItsHold) {
  StateMachineParameters p = params_.state_machine;
  p.pre_liftoff_thigh_max_lag_s = 0.020;
  p.hold_time_s = {0.100, 0.060};
  Rebuild(p);
  TouchDownDeflected();
  ASSERT_EQ(machine_->shank_state(), HopState::kThrust);
  const double shank_left_s = obs_.t_s;
  LetTheShankLeaveThrust();
  // The thigh holds on to T_hd = 100 ms, well past the shank's 20 ms.
  while (machine_->thigh_state() == HopState::kHold && obs_.t_s < shank_left_s + 0.1) Tick();
  ASSERT_EQ(machine_->thigh_state(), HopState::kThrust);
  EXPECT_GT(obs_.t_s - shank_left_s, 0.030);
  ExpectTheThighToLeaveAtTick(20);  // 20 ms of thrust
}

TEST_F(StateMachineTest, TheLargestLagLeavesThePTriggersAlone) {
  // Table 3.2's file: pre_liftoff_thigh_max_lag_s 2 s, the largest.
  ASSERT_EQ(params_.state_machine.pre_liftoff_thigh_max_lag_s, kPreLiftoffThighMaxLagRange_s.max);
  TouchDownDeflected();
  LetTheShankLeaveThrust();
  RunFor(0.200);
  EXPECT_EQ(machine_->thigh_state(), HopState::kThrust);
}

TEST_F(StateMachineTest, AWideKneeGapSendsTheThighSoonerThanTheLag) {
  // Straight by 45 ms after the shank left, each motor closing at 13 rad/s: a gap of 1.04 rad
  // takes 1.04 / (2 x 13) = 40 ms with both motors moving, so the thigh leaves 5 ms after the
  // shank (the measured motors here standing still), not the lag's 20 ms.
  LetTheShankLeaveWithAKneeGap(1.04, 0.020);
  ExpectTheThighToLeaveAtTick(5);
  RunFor(0.050);
  EXPECT_NEAR(command_.motor_setpoint_rad[plant::kLeftThigh], -0.09 * kGear, 1e-9);
}

TEST_F(StateMachineTest, ANarrowKneeGapLeavesTheThighToTheLag) {
  // A gap of 0.52 rad closes in 20 ms: the knee rule would wait 25 ms, the lag comes first.
  LetTheShankLeaveWithAKneeGap(0.52, 0.020);
  ExpectTheThighToLeaveAtTick(20);
}

TEST_F(StateMachineTest, AGapTooWideToCloseSendsTheThighWithTheShank) {
  // 1.30 rad at 13 rad/s each: 50 ms, beyond the 45 ms at once.
  LetTheShankLeaveWithAKneeGap(1.30);
  EXPECT_EQ(machine_->thigh_state(), HopState::kPreLiftoff);
}

TEST_F(StateMachineTest, TheKneeRuleTimesAThighHeldLongerFromItsOwnThrust) {
  // The thigh holds 100 ms, the shank 60 ms: timed from the shank, the 1.04 rad gap would send
  // the thigh the tick its THRUST began; timed from that THRUST it thrusts 5 ms.
  LetTheShankLeaveWithAKneeGap(1.04, kPreLiftoffThighMaxLagRange_s.max, {0.100, 0.060});
  while (machine_->thigh_state() == HopState::kHold && obs_.t_s < 1.0) Tick();
  ASSERT_EQ(machine_->thigh_state(), HopState::kThrust);
  ExpectTheThighToLeaveAtTick(5);
}

TEST_F(StateMachineTest, TheKneeRuleFollowsTheMeasuredGapAndIsOffAtItsLargestValue) {
  // The gap is measured every tick: the shank motor closing it at 13 rad/s (13 mrad a tick)
  // from 1.04 rad delays the thigh to tau + (1.04 - 13 tau) / 26 >= 0.045 s, tau = 10 ms.
  LetTheShankLeaveWithAKneeGap(1.04);
  for (int k = 1; k <= 10; ++k) {
    SetMotors(0.52, -0.52 + 0.013 * k);
    Tick();
    EXPECT_EQ(machine_->thigh_state(), k < 10 ? HopState::kThrust : HopState::kPreLiftoff)
        << k << " ms after the shank";
  }
  // Table 3.2's file: 2 s, the largest, and the lag's largest too: the p-triggers alone.
  ASSERT_EQ(params_.state_machine.pre_liftoff_knee_straight_by_s,
            kPreLiftoffKneeStraightByRange_s.max);
  Rebuild(params_.state_machine);
  TouchDownDeflected();
  SetMotors(0.65, -0.65);
  LetTheShankLeaveThrust();
  RunFor(0.200);
  EXPECT_EQ(machine_->thigh_state(), HopState::kThrust);
}

TEST_F(StateMachineTest, ALiftoffWithTheKneeMotorsAtOrPastStraightIsFlagged) {
  // The flag compares the shank motor with the thigh motor, link side: a shank motor at or
  // below the thigh motor aims the knee at or past its singularity stop (Fig. 3.6). Either
  // leg counts: here the right one, the left aimed 0.3 rad from straight.
  for (const double knee_motor_rad : {0.05, 0.0, -0.05}) {
    StartAt(0.58, 0.0, {-0.26, 0.26});
    FallAndStance();
    SetLinks(0.20, 0.20 + 0.30);
    SetMotors(0.20, 0.20 + 0.30);
    obs_.sensors.motor_angle_rad[plant::kRightShank] = kGear * (0.20 + knee_motor_rad);
    Tick(HopEvent::Kind::kLiftoff);
    SetLinks(-0.09, 0.18);
    SetMotors(-0.09, 0.18);  // every USEA closed: PRE_TOF at the next tick
    Tick();
    ASSERT_EQ(machine_->thigh_state(), HopState::kPreTof);
    const HopTick tof = Tick(HopEvent::Kind::kTof);
    ASSERT_TRUE(tof.completed.has_value());
    EXPECT_EQ(tof.completed->shank_unsafe_at_liftoff, knee_motor_rad <= 0.0)
        << "knee motor " << knee_motor_rad << " rad";
  }
}

TEST_F(StateMachineTest, LiftoffDuringThrustGoesToPreLiftoffAtOnce) {
  StartAt(0.58, 0.0, {-0.26, 0.26});
  obs_.torso.vertical_velocity_m_s = -0.5;
  Tick();
  obs_.torso.feet_on_ground = true;
  Tick(HopEvent::Kind::kTouchdown);
  RunFor(0.061);
  ASSERT_EQ(machine_->thigh_state(), HopState::kThrust);
  obs_.torso.feet_on_ground = false;
  SetMotors(0.0, 0.0);  // the USEAs still open: PRE_LO must not end yet
  Tick(HopEvent::Kind::kLiftoff);
  EXPECT_EQ(machine_->thigh_state(), HopState::kPreLiftoff);
  EXPECT_EQ(machine_->shank_state(), HopState::kPreLiftoff);
}

TEST_F(StateMachineTest, PreTofWaitsForEveryUseaToCloseThenTofEndsTheHop) {
  StartAt(0.58, 0.0, {-0.26, 0.26});
  FallAndStance();
  SetLinks(-0.09, 0.18);
  SetMotors(-0.09, 0.18 + 0.05);  // the shank USEA still 0.05 rad open
  const double yaw0 = 0.1;
  obs_.sensors.boom_yaw_rad = yaw0;
  Tick(HopEvent::Kind::kLiftoff);
  ASSERT_EQ(machine_->thigh_state(), HopState::kPreLiftoff);
  RunFor(0.010);
  EXPECT_EQ(machine_->thigh_state(), HopState::kPreLiftoff) << "a USEA is still open";
  SetMotors(-0.09, 0.18 + 0.01);
  // The flight moves the boom at a constant yaw rate: 0.1 rad/s at a level boom is
  // 0.1 x 2.17 m = 0.217 m/s (Eq. C.2, L + l/2 = 2.08 + 0.09 m).
  const double yaw_rate = 0.1;
  Tick();
  ASSERT_EQ(machine_->thigh_state(), HopState::kPreTof);
  // PRE_TOF sends the motors back to the last touchdown pose in T_pr_tof.
  for (int i = 0; i < 100; ++i) {
    obs_.sensors.boom_yaw_rad += yaw_rate * kPeriod;
    Tick();
  }
  obs_.sensors.boom_yaw_rad += yaw_rate * kPeriod;
  obs_.torso.height_m = 0.6;
  const HopTick tof = Tick(HopEvent::Kind::kTof);
  ASSERT_TRUE(tof.completed.has_value());
  EXPECT_EQ(tof.completed->index, 1);
  EXPECT_NEAR(tof.completed->height_m, 0.6, 1e-12);
  // The mean over the flight from lift-off: 112 ticks, the yaw moving in the last 101.
  EXPECT_NEAR(tof.completed->velocity_m_s, 0.1 * (2.08 + 0.09) * 101.0 / 112.0, 1e-6);
  EXPECT_EQ(machine_->thigh_state(), HopState::kPreTouchdown);
  EXPECT_EQ(machine_->hops_completed(), 1);
}

TEST_F(StateMachineTest, WithLeastSquaresTheHopVelocityIsTheSlopeOfTheFlightsPositions) {
  StateMachineParameters p = params_.state_machine;
  p.hop_velocity_least_squares = true;
  Rebuild(p);
  StartAt(0.58, 0.0, {-0.26, 0.26});
  FallAndStance();
  Tick(HopEvent::Kind::kLiftoff);
  // The flight of the test above: still for 11 ticks, then 0.1 rad/s of yaw (0.217 m/s at a
  // level boom) for 101, the last the TOF. The least-squares line through the 113 positions
  // (Python's statistics.linear_regression on t_k = k ms, x_k = 0.217 m/s x max(0, k - 11)
  // ms) has the slope 0.2107263623660922 m/s; the displacement over the time is
  // 0.217 x 101 / 112 = 0.1957 m/s.
  for (int i = 0; i < 11; ++i) Tick();
  for (int i = 0; i < 100; ++i) {
    obs_.sensors.boom_yaw_rad += 0.1 * kPeriod;
    Tick();
  }
  obs_.sensors.boom_yaw_rad += 0.1 * kPeriod;
  const HopTick tof = Tick(HopEvent::Kind::kTof);
  ASSERT_TRUE(tof.completed.has_value());
  EXPECT_NEAR(tof.completed->velocity_m_s, 0.2107263623660922, 1e-9);
}

TEST_F(StateMachineTest, NextHopParametersTakeOverAtTheTofAndStartRestoresTheFirst) {
  // The high jump's switch from its primary to its recovery values: from the next TOF on,
  // touchdown deflections from the vertical (thigh -0.35, shank +0.40 rad) whatever the
  // virtual leg, which the hop's 0.2 m/s would otherwise tilt.
  StateMachineParameters next = params_.state_machine;
  next.deflection_from_vertical = true;
  next.touchdown_deflection_rad = {0.35, 0.40};
  StartAt(0.58, 0.0, {-0.26, 0.26});
  machine_->SetNextHopParameters(next);
  FallAndStance();
  SetLinks(-0.09, 0.18);
  SetMotors(-0.09, 0.18);  // every USEA closed: PRE_TOF at the next tick
  Tick(HopEvent::Kind::kLiftoff);
  Tick();
  ASSERT_EQ(machine_->thigh_state(), HopState::kPreTof);
  const double yaw_rate = 0.2 / (2.08 + 0.09);  // 0.2 m/s along the boom's circle
  for (int i = 0; i < 100; ++i) {
    obs_.sensors.boom_yaw_rad += yaw_rate * kPeriod;
    Tick();
  }
  ASSERT_TRUE(Tick(HopEvent::Kind::kTof).completed.has_value());
  ASSERT_GT(std::abs(machine_->VirtualLegAngle(0.58, 0.2)), 0.01);
  RunFor(params_.state_machine.pre_touchdown_time_s + 0.002);
  EXPECT_NEAR(command_.motor_setpoint_rad[0], kGear * -0.35, 1e-6);
  EXPECT_NEAR(command_.motor_setpoint_rad[1], kGear * 0.40, 1e-6);
  // A new start is the constructor's values again: from the virtual leg, 0.26 rad.
  StartAt(0.58, 0.0, {-0.1, 0.1});
  obs_.torso.vertical_velocity_m_s = -0.5;
  Tick();
  RunFor(params_.state_machine.pre_touchdown_time_s + 0.002);
  EXPECT_NEAR(command_.motor_setpoint_rad[0], kGear * -0.26, 1e-6);
  EXPECT_NEAR(command_.motor_setpoint_rad[1], kGear * 0.26, 1e-6);
}

TEST_F(StateMachineTest, AFallIsAFault) {
  StartAt(0.58, 0.0, {-0.26, 0.26});
  obs_.torso.height_m = params_.safety.fall_torso_height_m - 0.001;
  const HopTick tick = Tick();
  EXPECT_EQ(tick.status.state, ControlStatus::State::kFault);
  EXPECT_NE(tick.status.message.find("fall"), std::string::npos) << tick.status.message;
}

TEST_F(StateMachineTest, StandingTheFirstTickOnTheGroundIsTheTouchdown) {
  // The ground launch starts with the feet down: no flight ends, so the detector reports no
  // touchdown; the machine takes the first tick on the ground for it, and only that one
  // (else HOLD would restart every tick and never reach THRUST).
  StartAt(0.47, 0.0, {-0.35, 0.40});
  obs_.torso.feet_on_ground = true;
  Tick();
  EXPECT_EQ(machine_->thigh_state(), HopState::kHold);
  RunFor(0.055);
  EXPECT_EQ(machine_->thigh_state(), HopState::kHold);
  RunFor(0.010);  // past T_hd = 60 ms
  EXPECT_EQ(machine_->thigh_state(), HopState::kThrust);
  EXPECT_EQ(machine_->shank_state(), HopState::kThrust);
}

TEST_F(StateMachineTest, AJointDeepInItsHardStopIsAFault) {
  const auto& lim = model_.parameters.joint_limits;
  const double depth = params_.safety.joint_limit_fault_rad;
  StartAt(0.58, 0.0, {-0.26, 0.26});
  // The left knee just short of the fault depth beyond its extension stop: contact only.
  obs_.sensors.joint_angle_rad[3] = lim.knee_max_rad + depth - 0.001;
  EXPECT_EQ(Tick().status.state, ControlStatus::State::kRunning);
  obs_.sensors.joint_angle_rad[3] = lim.knee_max_rad + depth + 0.001;
  const HopTick knee = Tick();
  EXPECT_EQ(knee.status.state, ControlStatus::State::kFault);
  EXPECT_NE(knee.status.message.find("left knee"), std::string::npos) << knee.status.message;
  EXPECT_NE(knee.status.message.find("safety.joint_limit_fault_rad"), std::string::npos)
      << knee.status.message;
  // The right hip below its lower stop, the same way.
  StartAt(0.58, 0.0, {-0.26, 0.26});
  obs_.sensors.joint_angle_rad[0] = lim.hip_min_rad - depth - 0.001;
  const HopTick hip = Tick();
  EXPECT_EQ(hip.status.state, ControlStatus::State::kFault);
  EXPECT_NE(hip.status.message.find("right hip"), std::string::npos) << hip.status.message;
}

TEST_F(StateMachineTest, NoSetpointBeyondTheJointLimits) {
  StartAt(0.58, 0.0, {-0.26, 0.26});
  machine_->SetThrust({1000.0, 0.0});  // far beyond any hop: 7.9 rad at the link
  obs_.torso.vertical_velocity_m_s = -0.5;
  Tick();
  obs_.torso.feet_on_ground = true;
  Tick(HopEvent::Kind::kTouchdown);
  RunFor(0.3);
  const double hip_max = model_.parameters.joint_limits.hip_max_rad;
  EXPECT_LE(command_.motor_setpoint_rad[plant::kLeftThigh], kGear * hip_max + 1e-9);
}

}  // namespace
}  // namespace kurmet::control
