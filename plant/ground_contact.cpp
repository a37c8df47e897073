#include "plant/ground_contact.hpp"

#include <cmath>

namespace kurmet::plant {

void CalcContactForce(const GroundParameters& g, const ContactPointState& s,
                      const Eigen::Vector3d& p, const Eigen::Vector3d& v, ContactForce& f) {
  if (s.mode == ContactMode::kAir) {
    f = ContactForce{};
    return;
  }
  f.stick_margin_n = 1;
  f.slip_speed_m_s = 1;
  const double penetration = -p.z();
  // The normal spring-damper never pulls the foot down (it is clamped at zero). It acts
  // from the located touchdown on, whatever the sign of the (round-off sized) penetration
  // there: the linear damper's force jumps at impact, and that jump must fall on the restart
  // at the root, not inside a later step.
  const double normal = g.normal_stiffness_n_m * penetration - g.normal_damping_n_s_m * v.z();
  f.normal_n = normal > 0.0 ? normal : 0.0;
  f.potential_energy_j =
      penetration > 0.0 ? 0.5 * g.normal_stiffness_n_m * penetration * penetration : 0.0;
  Eigen::Vector2d tangential;
  if (s.mode == ContactMode::kStick) {
    const Eigen::Vector2d stretch = p.head<2>() - s.anchor_m;
    tangential = -g.tangential_stiffness_n_m * stretch - g.tangential_damping_n_s_m * v.head<2>();
    f.stick_margin_n = g.static_friction * f.normal_n - tangential.norm();
    f.potential_energy_j += 0.5 * g.tangential_stiffness_n_m * stretch.squaredNorm();
  } else {
    tangential = -g.kinetic_friction * f.normal_n * s.slip_direction;
    f.slip_speed_m_s = v.head<2>().dot(s.slip_direction);
  }
  f.force_W_n << tangential, f.normal_n;
}

ContactPointState Touchdown(const Eigen::Vector3d& p) {
  ContactPointState s;
  s.mode = ContactMode::kStick;
  s.anchor_m = p.head<2>();
  return s;
}

ContactPointState BreakAway(const ContactForce& f, const Eigen::Vector3d& v) {
  ContactPointState s;
  s.mode = ContactMode::kSlip;
  // The point slides against the friction force it was holding; if that force is zero
  // (the normal force vanished), it slides along its velocity.
  Eigen::Vector2d d = -f.force_W_n.head<2>();
  if (d.norm() < 1e-12) d = v.head<2>();
  s.slip_direction = d.norm() > 1e-12 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
  return s;
}

ContactPointState Stick(const Eigen::Vector3d& p) {
  return Touchdown(p);  // anchored where it stands, the tangential spring relaxed
}

}  // namespace kurmet::plant
