// The immutable, validated KURMET model: the articulated tree of Table 2.1 with the masses
// and inertias of Tables A.1-A.3 expressed in the frames the dynamics uses, plus the actuator,
// contact and sensor parameters. Built once from PlantParameters; never changes afterwards.
//
// Frames and conventions (docs/ARCHITECTURE.md draws them):
//  - World W: origin on the ground below the boom pivot, z up, gravity along -z.
//  - Boom frame B (body of the pitch joint, boom + locked torso): origin at the pivot,
//    x along the boom outward, y forward (direction of travel for positive yaw rate),
//    z up when the boom is level. R_WB = Rz(yaw) * Ry(-elevation).
//  - Leg link frames are the thesis' D-H link frames: origin at the joint, x along the link
//    towards its distal end, z along the boom outward. Link angles are positive when the
//    foot swings forward (+y of B).
//  - Generalised coordinates q = [boom yaw, boom elevation, right hip, right knee,
//    left hip, left knee]; boom elevation = theta_B2 - pi/2 (App. C).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "plant/dc_motor.hpp"
#include "plant/gearbox.hpp"
#include "plant/plant_parameters.hpp"
#include "plant/spatial_algebra.hpp"
#include "plant/usea.hpp"

namespace kurmet::plant {

inline constexpr int kNumJoints = 6;     // boom yaw, boom elevation, 2 x (hip, knee)
inline constexpr int kNumActuators = 4;  // right thigh, right shank, left thigh, left shank
inline constexpr int kNumLegs = 2;       // right (nearer the pivot), left

enum Joint : int { kBoomYaw = 0, kBoomElevation, kRightHip, kRightKnee, kLeftHip, kLeftKnee };
enum Actuator : int { kRightThigh = 0, kRightShank, kLeftThigh, kLeftShank };
enum Leg : int { kRightLeg = 0, kLeftLeg };

/// The USEA direction: +1 for a thigh (spring pulls the link positive, hardstop pushes it
/// negative, Eq. 2.9), -1 for a shank (Eq. 2.10).
inline constexpr std::array<double, kNumActuators> kUseaDirection = {+1.0, -1.0, +1.0, -1.0};

struct PlantModel {
  PlantParameters parameters;  // as loaded and validated

  // Rigid-body tree. body[j] is the body moved by joint j; body[kBoomYaw] is massless.
  std::array<BodyInertia, kNumJoints> body;
  std::array<int, kNumJoints> parent = {-1,        kBoomYaw,       kBoomElevation,
                                        kRightHip, kBoomElevation, kLeftHip};
  SpatialInertia boom_inertia_B;  // body[kBoomElevation] about the pivot, in B (constant)
  Eigen::Vector3d pivot_W_m = Eigen::Vector3d::Zero();       // boom pivot in world
  Eigen::Matrix3d R_B_zscrew = Eigen::Matrix3d::Identity();  // leg zero frame in B
  std::array<double, kNumLegs> hip_x_B_m{};                  // hip positions along the boom axis
  // Leg bodies at zero link angle, in B: every leg joint turns about B's x axis, so a leg
  // body at absolute link angle phi has R_B_body = Rx(phi) * R_B_zscrew and its inertia is
  // these rotated about x (closed form, plant_dynamics.cpp). Unused for the boom joints.
  std::array<Eigen::Matrix3d, kNumJoints> leg_inertia_about_com_B0{};
  std::array<Eigen::Vector3d, kNumJoints> leg_com_B0{};
  double torso_centre_radius_m = 0;  // App. C: L + l/2

  // Foot: sphere centre along the shank x axis and the contact points in the shank frame.
  double foot_centre_x_m = 0;
  std::vector<Eigen::Vector3d> foot_points_shank_m;  // per foot, same for both
  int num_contact_points = 0;                        // both feet

  // Actuation constants used in the RHS (reciprocals and quotients of the parameters).
  UseaConstants usea;
  GearboxConstants gearbox;
  MotorConstants motor;
};

/// Builds the model; parameters must already be validated (LoadPlantParameters does that).
PlantModel BuildPlantModel(const PlantParameters& parameters);

/// Loads configs/plant/kurmet.yaml (or path) with overrides and builds the model.
PlantModel LoadPlantModel(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace kurmet::plant
