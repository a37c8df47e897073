// The one loop that runs any controller on any robot (RobotInterface), tick by tick: the
// workbench, the server's control thread, the tests and the tuner's evaluations all run
// sequences through RunController.
//
// It prepares the robot in the controller's start pose, then every tick reads the sensors,
// builds the observation (HostEstimator), asks the controller for the command, shows the
// observation to the hooks and, unless the controller is done or a stop was requested,
// sends the command (Write returns once the tick has elapsed). A sequence that does not
// run to its end stops safely: on a stop request or a controller fault (an exception from
// the controller is one) the motors hold for hold_s (at least one tick) with observations
// still flowing; on a robot fault the robot is commanded to hold once (the Galil keeps its servo
// loops on the positions; a faulted simulation refuses to advance).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/host_estimator.hpp"
#include "plant/plant_model.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::control {

struct RunHooks {
  /// Every tick's observation, t = 0 first, including the ticks of a safe stop (holding).
  std::function<void(const Observation& observation, bool holding)> on_observation;
  /// Asked before every command is sent: true ends the run (a stop, motors holding).
  std::function<bool()> stop_requested;
  /// After every tick sent to the robot (pacing, progress).
  std::function<void(double t_s)> after_tick;
};

struct RunSettings {
  EstimatorSettings estimator;
  double hold_s = 0.1;  // how long the motors hold after a stop or a controller fault
};

struct RunResult {
  enum class End {
    kCompleted,        // the controller said it was done
    kStopped,          // a stop was requested (motors held for hold_s)
    kControllerFault,  // the controller faulted (motors held for hold_s)
    kRobotFault,       // the robot could not be prepared or reported a fault
  };
  End end = End::kCompleted;
  std::string message;           // the fault, for the two fault ends
  double t_s = 0;                // robot time of the last observation before the end
  std::vector<HopEvent> events;  // detected from the observations, in order (not the hold's)
};

/// "completed", "stopped", "controller fault", "robot fault".
const char* RunEndName(RunResult::End end);

/// What the loop carries from one tick to the next. Kept with copies of a simulated robot
/// and of the controller at the end of a run, it lets the run go on from there, as often as
/// wanted, as if it had never ended (the training's test hops, each from a copy of one run
/// to its touchdown: control/hopping/test_hop.hpp).
struct RunState {
  HostEstimator estimator;
  plant::MotorCommand holding;  // the setpoints Prepare held the robot with
  double t_s = 0;               // robot time of the last observation
  /// The command the controller gave with its last observation, not sent because it said
  /// it was done: ContinueRun sends it first.
  std::optional<plant::MotorCommand> unsent;
};

/// model: the host's knowledge of the robot (geometry, sensor resolutions) for decoding.
/// With end_state, the loop's state at the end is kept there (for ContinueRun).
RunResult RunController(plant::RobotInterface& robot, const plant::PlantModel& model,
                        Controller& controller, const RunHooks& hooks = {},
                        const RunSettings& settings = {},
                        std::optional<RunState>* end_state = nullptr);

/// The loop of RunController from *state on: the unsent command goes out first (a stop
/// requested first ends the run), then the ticks go on. The robot and the controller are
/// those the state was left with, or copies of them; the result has this part's events.
/// The estimator is the state's: settings.estimator is not used, settings.hold_s is.
RunResult ContinueRun(plant::RobotInterface& robot, Controller& controller, RunState& state,
                      const RunHooks& hooks = {}, const RunSettings& settings = {});

}  // namespace kurmet::control
