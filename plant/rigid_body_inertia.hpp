// Conversions from the thesis' inertia tables to the tensors the dynamics uses.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

inline Eigen::Vector3d ToVector(const Vec3Param& v) {
  return {v[0], v[1], v[2]};
}

/// The inertia tensor about the frame origin. Table A.3 lists products of inertia
/// P_xy = ∫xy dm; the tensor's off-diagonal entries are their negatives.
inline Eigen::Matrix3d InertiaTensorAboutOrigin(const InertiaParam& i) {
  Eigen::Matrix3d t;
  t << i.xx, -i.xy, -i.xz,  //
      -i.xy, i.yy, -i.yz,   //
      -i.xz, -i.yz, i.zz;
  return t;
}

/// Parallel-axis theorem: the tensor about the centre of mass c from the one about the origin.
inline Eigen::Matrix3d InertiaAboutCom(const Eigen::Matrix3d& about_origin, double mass_kg,
                                       const Eigen::Vector3d& com_m) {
  return about_origin -
         mass_kg * (com_m.squaredNorm() * Eigen::Matrix3d::Identity() - com_m * com_m.transpose());
}

/// Why a tensor about the centre of mass is not a physical rigid body, if it is not:
/// it must be symmetric positive definite and its principal moments must satisfy the
/// triangle inequality (A + B >= C).
std::optional<std::string> PhysicalInertiaProblem(const Eigen::Matrix3d& about_com);

}  // namespace kurmet::plant
