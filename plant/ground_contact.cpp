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

ContactPointState NextContactPointState(const ContactPointState& s, const Eigen::Vector3d& p,
                                        const Eigen::Vector3d& v, const ContactForce& f,
                                        bool frictionless, GuardCrossings crossings) {
  if (s.mode == ContactMode::kAir) {
    return crossings.height < 0 || p.z() < 0.0 ? Touchdown(p) : s;
  }
  if (crossings.height > 0 || p.z() > 0.0) return ContactPointState{};
  const bool guard_fell = crossings.stick_slip < 0;
  if (s.mode == ContactMode::kStick && (guard_fell || f.stick_margin_n < 0.0 || frictionless)) {
    return BreakAway(f, v);
  }
  if (s.mode == ContactMode::kSlip && !frictionless && (guard_fell || f.slip_speed_m_s < 0.0)) {
    return Stick(p);
  }
  return s;
}

}  // namespace kurmet::plant
