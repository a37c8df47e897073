// The one runner's contract, on a scripted robot that records what it is told: the order of
// prepare, observe, update, write; the end when the controller is done; and the safe stop
// (motors holding) on a stop request, a controller fault, an exception and a robot fault.
#include "control/runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "plant/plant_config.hpp"

namespace kurmet::control {
namespace {

constexpr double kTick_s = 1e-3;

// A robot that does nothing physical: time advances by a tick per Write or HoldMotors, its
// right foot switch closes from tick 3 on, and it can be told to fail.
class ScriptedRobot final : public plant::RobotInterface {
 public:
  std::string backend() const override { return "scripted"; }
  double control_period_s() const override { return kTick_s; }
  plant::RobotStatus Prepare(const plant::StartPose& pose, plant::MotorCommand* holding) override {
    prepared.push_back(pose);
    ticks = 0;
    holding->motor_setpoint_rad = {1, 2, 3, 4};
    return prepare_ok ? plant::RobotStatus{} : plant::RobotStatus{false, "holder jammed"};
  }
  plant::SensorReadings Read() override {
    plant::SensorReadings r;
    r.t_s = static_cast<double>(ticks) * kTick_s;
    r.boom_pitch_counts = 2500;  // the boom level (pi/2 at 10 000 counts per rev)
    r.foot_contact = {ticks >= 3, false};
    ++reads;
    return r;
  }
  plant::RobotStatus Write(const plant::MotorCommand& command) override {
    writes.push_back(command);
    ++ticks;
    if (fail_write_at >= 0 && static_cast<long>(writes.size()) > fail_write_at) {
      return {false, "amplifier fault"};
    }
    return {};
  }
  plant::RobotStatus HoldMotors() override {
    ++holds;
    ++ticks;
    return {};
  }

  std::vector<plant::StartPose> prepared;
  std::vector<plant::MotorCommand> writes;
  int holds = 0, reads = 0;
  long ticks = 0;
  bool prepare_ok = true;
  long fail_write_at = -1;  // the Write with this index (0-based) and later ones fail
};

// Commands motor 0 to 10 + tick index and ends, faults or throws at a given tick.
class TickController final : public Controller {
 public:
  enum class Then { kDone, kFault, kThrow };
  TickController(long end_at, Then then) : end_at_(end_at), then_(then) {}
  plant::StartPose start_pose() const override { return {0.55, -0.1, 0.2}; }
  void Start(const plant::MotorCommand& holding, double period) override {
    holding_ = holding;
    period_ = period;
  }
  ControlStatus Update(const Observation& o, plant::MotorCommand* command) override {
    seen.push_back(o.t_s);
    if (static_cast<long>(seen.size()) - 1 == end_at_) {
      if (then_ == Then::kDone) return ControlStatus::Done();
      if (then_ == Then::kFault) return ControlStatus::Fault("knee past its limit");
      throw std::runtime_error("spline of negative duration");
    }
    *command = holding_;
    command->motor_setpoint_rad[0] = 10.0 + static_cast<double>(seen.size() - 1);
    return ControlStatus::Running();
  }
  std::vector<double> seen;
  plant::MotorCommand holding_;
  double period_ = 0;

 private:
  const long end_at_;
  const Then then_;
};

const plant::PlantModel& Model() {
  static const plant::PlantModel model = plant::LoadPlantModel(plant::DefaultPlantConfigPath());
  return model;
}

struct Recorded {
  std::vector<std::pair<double, bool>> observations;  // (t, holding)
  std::vector<double> after;
};

RunHooks Recording(Recorded& r, std::function<bool()> stop = {}) {
  RunHooks hooks;
  hooks.on_observation = [&r](const Observation& o, bool holding) {
    r.observations.emplace_back(o.t_s, holding);
  };
  hooks.after_tick = [&r](double t) { r.after.push_back(t); };
  hooks.stop_requested = std::move(stop);
  return hooks;
}

/// The scripted robot's right foot switch closes at tick 3: the host's touchdown comes after
/// the 2-tick debounce.
void ExpectOnlyATouchdownAtTick4(const std::vector<HopEvent>& events) {
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, HopEvent::Kind::kTouchdown);
  EXPECT_DOUBLE_EQ(events[0].t_s, 4 * kTick_s);
}

TEST(Runner, RunsTheControllerTickByTickUntilItIsDone) {
  ScriptedRobot robot;
  TickController controller(5, TickController::Then::kDone);
  Recorded rec;
  const RunResult r = RunController(robot, Model(), controller, Recording(rec));
  EXPECT_EQ(r.end, RunResult::End::kCompleted);
  ASSERT_EQ(robot.prepared.size(), 1u);
  EXPECT_DOUBLE_EQ(robot.prepared[0].torso_height_m, 0.55);
  EXPECT_DOUBLE_EQ(controller.holding_.motor_setpoint_rad[3], 4.0) << "Start got the holding";
  EXPECT_DOUBLE_EQ(controller.period_, kTick_s);
  // Ticks 0..5 observed, the commands of ticks 0..4 sent, nothing after done; no hold.
  ASSERT_EQ(controller.seen.size(), 6u);
  ASSERT_EQ(robot.writes.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(controller.seen[k], k * kTick_s);
    EXPECT_DOUBLE_EQ(robot.writes[k].motor_setpoint_rad[0], 10.0 + k);
  }
  EXPECT_EQ(robot.holds, 0);
  ASSERT_EQ(rec.observations.size(), 6u);
  for (const auto& [t, holding] : rec.observations) EXPECT_FALSE(holding);
  ASSERT_EQ(rec.after.size(), 5u);
  EXPECT_DOUBLE_EQ(rec.after.back(), 5 * kTick_s);
  EXPECT_DOUBLE_EQ(r.t_s, 5 * kTick_s);
  // The right switch closed at tick 3: the host's touchdown after the 2-tick debounce.
  ExpectOnlyATouchdownAtTick4(r.events);
}

// Commands motor 0 to 10 + tick index every tick; says it is done at pause_at, command given.
class PausingController final : public Controller {
 public:
  plant::StartPose start_pose() const override { return {0.55, -0.1, 0.2}; }
  void Start(const plant::MotorCommand&, double) override {}
  ControlStatus Update(const Observation& o, plant::MotorCommand* command) override {
    const long k = std::lround(o.t_s / kTick_s);
    command->motor_setpoint_rad[0] = 10.0 + static_cast<double>(k);
    return k == pause_at || k == 8 ? ControlStatus::Done() : ControlStatus::Running();
  }
  long pause_at = 3;
};

TEST(Runner, ARunEndedDoneGoesOnFromItsStateAsIfItHadNotEnded) {
  ScriptedRobot robot;
  PausingController controller;
  std::optional<RunState> state;
  const RunResult first = RunController(robot, Model(), controller, {}, {}, &state);
  ASSERT_EQ(first.end, RunResult::End::kCompleted);
  ASSERT_TRUE(state && state->unsent);
  EXPECT_EQ(robot.writes.size(), 3u) << "the commands of ticks 0-2; tick 3's kept unsent";
  EXPECT_TRUE(first.events.empty()) << "the foot switch closed at tick 3, not yet debounced";
  controller.pause_at = -1;
  Recorded rec;
  const RunResult rest = ContinueRun(robot, controller, *state, Recording(rec));
  EXPECT_EQ(rest.end, RunResult::End::kCompleted);
  EXPECT_EQ(robot.prepared.size(), 1u) << "no second Prepare";
  // Tick 3's command goes out first, then ticks 4-7's; tick 8 ends it.
  ASSERT_EQ(robot.writes.size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(robot.writes[k].motor_setpoint_rad[0], 10.0 + k);
  ASSERT_EQ(rec.after.size(), 5u);
  EXPECT_DOUBLE_EQ(rec.after.front(), 4 * kTick_s);
  EXPECT_DOUBLE_EQ(rest.t_s, 8 * kTick_s);
  // The estimator's debounce went on counting across the pause: the touchdown at tick 4, as
  // in an uninterrupted run (the test above).
  ExpectOnlyATouchdownAtTick4(rest.events);
}

TEST(Runner, AContinuedRunAskedToStopFirstSendsNothingAndHolds) {
  ScriptedRobot robot;
  PausingController controller;
  std::optional<RunState> state;
  RunController(robot, Model(), controller, {}, {}, &state);
  ASSERT_TRUE(state);
  Recorded rec;
  RunSettings settings;
  settings.hold_s = 0.002;
  const RunResult rest =
      ContinueRun(robot, controller, *state, Recording(rec, [] { return true; }), settings);
  EXPECT_EQ(rest.end, RunResult::End::kStopped);
  EXPECT_EQ(robot.writes.size(), 3u) << "the unsent command stayed unsent";
  EXPECT_EQ(robot.holds, 2);
}

TEST(Runner, AStopRequestEndsTheRunWithTheMotorsHolding) {
  ScriptedRobot robot;
  TickController controller(1000, TickController::Then::kDone);
  Recorded rec;
  RunSettings settings;
  settings.hold_s = 0.010;
  const RunResult r =
      RunController(robot, Model(), controller,
                    Recording(rec, [&] { return robot.writes.size() == 3; }), settings);
  EXPECT_EQ(r.end, RunResult::End::kStopped);
  EXPECT_EQ(robot.writes.size(), 3u) << "no command after the stop";
  EXPECT_EQ(robot.holds, 10) << "hold_s of holding";
  // Observations keep flowing while holding: one per hold tick and one after the last.
  int holding = 0;
  for (const auto& [t, h] : rec.observations) holding += h;
  EXPECT_EQ(holding, 11);
  EXPECT_TRUE(rec.observations.back().second);
  EXPECT_DOUBLE_EQ(r.t_s, 3 * kTick_s) << "the time the controller's run ended";
}

TEST(Runner, AControllerFaultOrExceptionEndsTheRunHolding) {
  for (const auto then : {TickController::Then::kFault, TickController::Then::kThrow}) {
    ScriptedRobot robot;
    TickController controller(2, then);
    RunSettings settings;
    settings.hold_s = 0.005;
    const RunResult r = RunController(robot, Model(), controller, {}, settings);
    EXPECT_EQ(r.end, RunResult::End::kControllerFault);
    EXPECT_EQ(robot.writes.size(), 2u);
    EXPECT_EQ(robot.holds, 5);
    EXPECT_NE(r.message.find(then == TickController::Then::kFault ? "knee past its limit"
                                                                  : "negative duration"),
              std::string::npos)
        << r.message;
  }
}

TEST(Runner, ARobotFaultIsCommandedToHoldOnce) {
  ScriptedRobot robot;
  robot.fail_write_at = 3;
  TickController controller(1000, TickController::Then::kDone);
  const RunResult r = RunController(robot, Model(), controller);
  EXPECT_EQ(r.end, RunResult::End::kRobotFault);
  EXPECT_EQ(r.message, "amplifier fault");
  EXPECT_EQ(robot.writes.size(), 4u);
  EXPECT_EQ(robot.holds, 1);
}

TEST(Runner, ARobotThatCannotBePreparedNeverReceivesACommand) {
  ScriptedRobot robot;
  robot.prepare_ok = false;
  TickController controller(5, TickController::Then::kDone);
  const RunResult r = RunController(robot, Model(), controller);
  EXPECT_EQ(r.end, RunResult::End::kRobotFault);
  EXPECT_NE(r.message.find("holder jammed"), std::string::npos) << r.message;
  EXPECT_TRUE(robot.writes.empty());
  EXPECT_TRUE(controller.seen.empty());
  EXPECT_EQ(robot.holds, 1);
}

TEST(Runner, EvenAZeroHoldTimeHoldsForOneTick) {
  ScriptedRobot robot;
  TickController controller(1000, TickController::Then::kDone);
  RunSettings settings;
  settings.hold_s = 0.0;
  const RunResult r =
      RunController(robot, Model(), controller, RunHooks{{}, [] { return true; }, {}}, settings);
  EXPECT_EQ(r.end, RunResult::End::kStopped);
  EXPECT_TRUE(robot.writes.empty());
  EXPECT_EQ(robot.holds, 1);
}

}  // namespace
}  // namespace kurmet::control
