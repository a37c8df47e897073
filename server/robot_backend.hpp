// The robot behind kurmetd, as the control thread sees it: the RobotInterface the runner
// drives, the host's model of that robot (geometry and sensor scales for decoding, limits
// for checking specs) and, for a simulated robot, its ground truth for telemetry. One
// implementation per --robot: "sim" today (SimRobotBackend); the Galil link slots in as a
// second one. Used only by the control thread (never thread-safe), except model(), which is
// immutable, and connected(), which any thread may call.
#pragma once

#include <memory>
#include <string>

#include "plant/plant_model.hpp"
#include "plant/plant_sample.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::server {

class RobotBackend {
 public:
  virtual ~RobotBackend() = default;

  virtual std::string name() const = 0;
  /// The link to the robot is up (a simulated robot always is).
  virtual bool connected() const = 0;
  /// The integrator configuration a simulated robot runs; empty for hardware.
  virtual std::string integrator() const = 0;
  /// The backend can report ground truth (the simulator's state); hardware cannot.
  virtual bool has_ground_truth() const = 0;

  /// The robot the sequences run on.
  virtual plant::RobotInterface& robot() = 0;
  /// The host's model of the robot (immutable: any thread may read it).
  virtual const plant::PlantModel& model() const = 0;
  /// The full state now (has_ground_truth() only).
  virtual plant::PlantSample GroundTruth() = 0;
  /// Turns the motors off at once (an emergency stop); true if they are now off. The default
  /// is for a robot without amplifiers to disable (the simulated one): nothing, its sequence
  /// ends holding.
  virtual bool MotorsOff() { return false; }
  /// From any thread: the robot abandons what it is doing at its next exchange (an
  /// emergency stop while Prepare servoes the legs). The simulated robot's Prepare is
  /// instant: nothing.
  virtual void RequestAbort() {}
  /// On the control thread after every sequence that did not fault: the robot settles to
  /// hold (the Galil ends its contour, the motors hold with the servo on). Nothing for the
  /// simulated robot, which does not advance while idle.
  virtual void EndSequence() {}
};

}  // namespace kurmet::server
