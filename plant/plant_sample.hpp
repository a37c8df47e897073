// One row of the ground truth per tick: what a trajectory log and the event detector see.
#pragma once

#include <Eigen/Core>
#include <array>
#include <ostream>

#include "plant/plant_simulator.hpp"

namespace kurmet::plant {

struct PlantSample {
  double t_s = 0;
  double torso_height_m = 0;
  double torso_vertical_velocity_m_s = 0;
  double torso_horizontal_velocity_m_s = 0;
  double boom_yaw_rad = 0;
  double boom_elevation_rad = 0;
  std::array<double, 4> joint_angle_rad{};  // right hip, right knee, left hip, left knee
  std::array<double, kNumActuators> motor_angle_rad{};  // motor side
  std::array<double, kNumActuators> motor_setpoint_current_a{};
  std::array<double, kNumActuators> armature_current_a{};
  std::array<double, kNumActuators> usea_torque_nm{};  // link side
  std::array<Eigen::Vector3d, kNumLegs> foot_force_W_n{};
  std::array<bool, kNumLegs> foot_loaded{};
  double mechanical_energy_j = 0;
};

/// Samples the simulator's current state from its cached forces (PlantSimulator::EvalForces,
/// already current after a tick); changes nothing in the simulator.
PlantSample SamplePlant(const PlantSimulator& sim);

/// The few quantities the event detector needs, read without evaluating the plant.
struct TorsoObservation {
  double t_s = 0;
  double torso_height_m = 0;
  double torso_vertical_velocity_m_s = 0;
  bool feet_on_ground = false;  // any contact point of either foot touching the ground
};
TorsoObservation ObserveTorso(const PlantSimulator& sim);

/// True when a foot has a contact point on the ground (the committed contact modes).
bool FootOnGround(const PlantModel& model, const HybridState& hybrid, int leg);

/// CSV with a header naming every column and its unit; one row per sample.
void WriteCsvHeader(std::ostream& out);
void WriteCsvRow(std::ostream& out, const PlantSample& s);

}  // namespace kurmet::plant
