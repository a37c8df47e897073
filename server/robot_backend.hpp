// The robot behind kurmetd, as the control thread sees it: the RobotInterface the runner
// drives, the host's model of that robot (geometry and sensor scales for decoding, limits
// for checking specs) and, for a simulated robot, its ground truth for telemetry. One
// implementation per --robot: "sim" today (SimRobotBackend); the Galil link slots in as a
// second one. Used only by the control thread (never thread-safe), except model(), which is
// immutable.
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
};

}  // namespace kurmet::server
