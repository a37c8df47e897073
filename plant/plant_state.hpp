// The small mutable state of the plant: a continuous vector for the integrator and the
// discrete (hybrid) state that changes only at control ticks or located roots.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "plant/ground_contact.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::plant {

/// Continuous state: q (6), q' (6), motor angles (4, motor side), motor rates (4).
inline constexpr int kNumStates = 2 * kNumJoints + 2 * kNumActuators;
using StateVector = Eigen::Matrix<double, kNumStates, 1>;

namespace state_index {
inline constexpr int kJointAngle = 0;
inline constexpr int kJointRate = kNumJoints;
inline constexpr int kMotorAngle = 2 * kNumJoints;
inline constexpr int kMotorRate = 2 * kNumJoints + kNumActuators;
}  // namespace state_index

inline double& JointAngle(StateVector& y, int j) {
  return y[state_index::kJointAngle + j];
}
inline double& JointRate(StateVector& y, int j) {
  return y[state_index::kJointRate + j];
}
inline double& MotorAngle(StateVector& y, int a) {
  return y[state_index::kMotorAngle + a];
}
inline double& MotorRate(StateVector& y, int a) {
  return y[state_index::kMotorRate + a];
}

/// Discrete state: contact modes and anchors, and the test fixtures that lock joints
/// (the drop-test holder, "legs locked" physics checks).
struct HybridState {
  std::vector<ContactPointState> contact;  // right foot points, then left foot points
  std::array<bool, kNumJoints> joint_locked{};
};

/// Input held constant between ticks (zero-order hold): the amplifier current commands.
struct PlantInput {
  std::array<double, kNumActuators> commanded_current_a{};
};

HybridState InitialHybridState(const PlantModel& model);

}  // namespace kurmet::plant
