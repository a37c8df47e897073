// A controller turns the host's observation of the robot into motor setpoints, once per
// control tick (ros2_control's controller update(time, period) returning a status). It
// names the pose the robot starts from, learns the setpoints that hold it there, and then
// runs tick by tick until it is done or faults; its own result (a plain C++ struct) is read
// from it afterwards. Controllers never see ground truth or the robot behind the interface:
// the same controller runs on the simulated robot and on the Galil (control/runner.hpp).
#pragma once

#include <string>

#include "control/observation.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::control {

struct ControlStatus {
  enum class State { kRunning, kDone, kFault };
  State state = State::kRunning;
  std::string message;  // kFault: what went wrong (a limit that would damage the robot, ...)

  static ControlStatus Running() { return {}; }
  static ControlStatus Done() { return {State::kDone, {}}; }
  static ControlStatus Fault(std::string message) { return {State::kFault, std::move(message)}; }
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// The pose the robot is brought to before the first tick.
  virtual plant::StartPose start_pose() const = 0;
  /// Called once, after the robot was prepared: the setpoints holding it in start_pose()
  /// and the robot's control period.
  virtual void Start(const plant::MotorCommand& holding, double control_period_s) = 0;
  /// One tick, t = 0 first: fills *command with the setpoints for the coming tick. kDone
  /// ends the run at this tick (the command is not sent; a ContinueRun of the run sends it
  /// first); kFault ends it with the motors holding.
  virtual ControlStatus Update(const Observation& observation, plant::MotorCommand* command) = 0;
};

}  // namespace kurmet::control
