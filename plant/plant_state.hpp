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

/// The guards (root functions) of the hybrid system, in the order the integrator sees them:
/// for each contact point its height and its stick/slip guard, then each USEA's hardstop gap,
/// then each leg joint's distance above its lower and below its upper limit (right hip, right
/// knee, left hip, left knee). plant_dynamics.hpp RootsFromEvaluation computes them.
class RootLayout {
 public:
  enum class Kind { kContactHeight, kStickSlip, kHardstop, kLowerJointLimit, kUpperJointLimit };
  /// What one guard watches: its kind and its contact point, actuator or joint.
  struct Guard {
    Kind kind;
    int index;
  };

  explicit constexpr RootLayout(int num_contact_points) : num_contact_points_(num_contact_points) {}

  static constexpr int ContactHeight(int contact_point) { return 2 * contact_point; }
  static constexpr int StickSlip(int contact_point) { return 2 * contact_point + 1; }
  constexpr int Hardstop(int actuator) const { return 2 * num_contact_points_ + actuator; }
  /// joint: a leg joint, kRightHip to kLeftKnee.
  constexpr int LowerJointLimit(int joint) const {
    return Hardstop(kNumActuators) + 2 * (joint - kRightHip);
  }
  constexpr int UpperJointLimit(int joint) const { return LowerJointLimit(joint) + 1; }
  constexpr int size() const { return UpperJointLimit(kLeftKnee) + 1; }

  constexpr Guard Decode(int root) const {
    if (root < Hardstop(0))
      return {root % 2 == 0 ? Kind::kContactHeight : Kind::kStickSlip, root / 2};
    if (root < LowerJointLimit(kRightHip)) return {Kind::kHardstop, root - Hardstop(0)};
    const int offset = root - LowerJointLimit(kRightHip);
    return {offset % 2 == 0 ? Kind::kLowerJointLimit : Kind::kUpperJointLimit,
            kRightHip + offset / 2};
  }

 private:
  int num_contact_points_;
};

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
