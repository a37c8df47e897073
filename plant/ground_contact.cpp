#include "plant/ground_contact.hpp"

#include <cmath>

namespace kurmet::plant {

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
