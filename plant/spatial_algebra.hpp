// Spatial (6-D) vectors and the compact spatial inertia used by the rigid-body algorithms
// (Featherstone, RBDA ch. 2): motion vectors [w; v_O], force vectors [n_O; f], both about a
// common reference point.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Mass properties of one rigid body in its own frame.
struct BodyInertia {
  double mass_kg = 0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_com_kg_m2 = Eigen::Matrix3d::Zero();
};

/// Spatial inertia about the reference point in compact form: mass m, first moment h = m c
/// and rotational inertia about the point; I * [w; v_O] = [I_O w + h x v_O; m v_O - h x w].
struct SpatialInertia {
  double mass_kg = 0;
  Eigen::Vector3d first_moment_kg_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotational_kg_m2 = Eigen::Matrix3d::Zero();

  /// The body with orientation R and frame origin o relative to the reference point.
  static SpatialInertia Of(const BodyInertia& b, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& o) {
    SpatialInertia I;
    if (b.mass_kg == 0.0) return I;
    const Eigen::Vector3d c = o + R * b.com_m;
    I.mass_kg = b.mass_kg;
    I.first_moment_kg_m = b.mass_kg * c;
    I.rotational_kg_m2 =
        R * b.inertia_about_com_kg_m2 * R.transpose() +
        b.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    return I;
  }

  Vector6d operator*(const Vector6d& v) const {
    Vector6d f;
    f.head<3>() = rotational_kg_m2 * v.head<3>() + first_moment_kg_m.cross(v.tail<3>());
    f.tail<3>() = mass_kg * v.tail<3>() - first_moment_kg_m.cross(v.head<3>());
    return f;
  }

  SpatialInertia& operator+=(const SpatialInertia& o) {
    mass_kg += o.mass_kg;
    first_moment_kg_m += o.first_moment_kg_m;
    rotational_kg_m2 += o.rotational_kg_m2;
    return *this;
  }
};

/// Spatial motion cross product v x m.
inline Vector6d CrossMotion(const Vector6d& v, const Vector6d& m) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(m.head<3>());
  r.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return r;
}

/// Spatial force cross product v x* f.
inline Vector6d CrossForce(const Vector6d& v, const Vector6d& f) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  r.tail<3>() = v.head<3>().cross(f.tail<3>());
  return r;
}

}  // namespace kurmet::plant
