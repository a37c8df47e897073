#include "plant/held_pose.hpp"

#include <algorithm>
#include <cmath>

#include "plant/gearbox.hpp"
#include "plant/plant_dynamics.hpp"
#include "plant/usea.hpp"

namespace kurmet::plant {
namespace {

// Held poses stay below this fraction of the boom's reach above the pivot (the boom near
// vertical is outside anything the robot does).
constexpr double kMaxReachFraction = 0.9;

}  // namespace

HeldPose MakeHeldPose(const PlantModel& model, const StartPose& start) {
  const PlantParameters& p = model.parameters;
  HeldPose pose;
  StateVector& y = pose.state;
  y.setZero();
  y[kBoomElevation] =
      std::asin((start.torso_height_m - p.boom.pivot_height_m) / model.torso_centre_radius_m);
  // Eq. C.2 inverted: the yaw rate that carries the torso at the horizontal velocity.
  y[state_index::kJointRate + kBoomYaw] =
      start.horizontal_velocity_m_s / (model.torso_centre_radius_m * std::cos(y[kBoomElevation]));
  for (int hip : {kRightHip, kLeftHip}) {
    y[hip] = start.thigh_rad;
    y[hip + 1] = start.shank_rad - start.thigh_rad;  // theta_k = theta_s - theta_h (Eq. 2.4)
  }
  // Gravity on the legs in this pose, with the boom held: Q_hip = tau_t + tau_s and
  // Q_knee = tau_s (Eq. 2.1-2.2) must balance it.
  const Vector6d gravity = CalcBiasForces(model, y);  // rates are zero: the gravity load
  std::array<double, kNumActuators> link_torque{};
  link_torque[kRightShank] = gravity[kRightKnee];
  link_torque[kRightThigh] = gravity[kRightHip] - gravity[kRightKnee];
  link_torque[kLeftShank] = gravity[kLeftKnee];
  link_torque[kLeftThigh] = gravity[kLeftHip] - gravity[kLeftKnee];
  std::array<double, kNumActuators> link_angle{}, link_rate{};
  LinkAngles(y, link_angle, link_rate);
  for (int a = 0; a < kNumActuators; ++a) {
    const double extension = StaticUseaExtension(p.usea, kUseaDirection[a], link_torque[a]);
    const double motor = p.gearbox.ratio * (link_angle[a] + kUseaDirection[a] * extension);
    MotorAngle(y, a) = motor;
    // The PD holds the load with a steady error: current = gearbox torque / k_t.
    const double current =
        GearboxInputTorque(p.gearbox, link_torque[a], 0.0) / p.motor.torque_constant_nm_a;
    pose.motor_setpoints_rad[a] = motor + current / p.position_loop.proportional_gain_a_rad;
  }
  return pose;
}

double MaxHeldTorsoHeight(const PlantModel& model) {
  return model.parameters.boom.pivot_height_m + kMaxReachFraction * model.torso_centre_radius_m;
}

double LowestFootPointHeight(const PlantModel& model, const StartPose& pose) {
  const HeldPose held = MakeHeldPose(model, pose);
  Kinematics kin;
  CalcKinematics(model, held.state, kin);
  double lowest = kin.p_W_point[0].z();
  for (int c = 1; c < model.num_contact_points; ++c)
    lowest = std::min(lowest, kin.p_W_point[c].z());
  return lowest;
}

}  // namespace kurmet::plant
