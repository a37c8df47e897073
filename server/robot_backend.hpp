// The robot behind kurmetd, as the control thread sees it: the RobotInterface the sequences
// drive, plus what a sequence needs around it (preparing a pose, observing the torso,
// sampling telemetry). One implementation per --robot: "sim" today (SimRobotBackend); the
// Galil link slots in as a second one. Used only by the control thread (never thread-safe).
#pragma once

#include <string>
#include <vector>

#include "plant/drop_test.hpp"
#include "plant/plant_sample.hpp"
#include "plant/robot_interface.hpp"
#include "plant/sensors.hpp"

namespace kurmet::server {

class RobotBackend {
 public:
  virtual ~RobotBackend() = default;

  virtual std::string name() const = 0;
  /// The link to the robot is up (a simulated robot always is).
  virtual bool connected() const = 0;
  virtual double control_period_s() const = 0;
  /// The integrator configuration a simulated robot runs; empty for hardware.
  virtual std::string integrator() const = 0;
  /// The backend can report ground truth (the simulator's state); hardware cannot.
  virtual bool has_ground_truth() const = 0;

  /// The robot the sequences command, one tick per Write() / HoldMotors().
  virtual plant::RobotInterface& robot() = 0;

  /// Problems with drop settings on this robot, each naming the field and its range.
  virtual std::vector<std::string> CheckDrop(const plant::DropSettings& settings) const = 0;
  /// Brings the robot to the held pose of a drop and fills the motor command that holds it
  /// there (the simulated robot starts afresh in that pose, at t = 0).
  virtual plant::RobotStatus PrepareDrop(const plant::DropSettings& settings,
                                         plant::MotorCommand* hold) = 0;

  /// Torso height, vertical velocity and foot contact now, for the hop event detector.
  virtual plant::TorsoObservation ObserveTorso() = 0;
  /// The full state now (has_ground_truth() only).
  virtual plant::PlantSample GroundTruth() = 0;
  /// The sensors now, decoded to SI, as the host reads them.
  virtual plant::DecodedSensors Sensors() = 0;
};

}  // namespace kurmet::server
