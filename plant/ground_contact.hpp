// Penalty ground contact at one point (Sec. 2.3.4, Table A.10), with stick and slip.
//
// A point below the ground (z < 0) feels a normal spring-damper that never pulls, and a
// tangential spring-damper to its anchor, the ground point it first touched. While the
// tangential force stays inside the static friction cone (mu_s F_n) the point sticks.
//
// Sliding: the thesis' simulator reset a sliding point's anchor to directly above the point
// at every integration step while it slid (footnote, Sec. 2.5.2), so the tangential spring
// force collapsed to zero each step and the friction actually transmitted depended on the
// step size: neither mu_k F_n nor mu_s F_n. Here a sliding point feels exactly the Coulomb
// force mu_k F_n against its slip direction, whatever the step. Break-away (|F_t| reaching
// mu_s F_n) and the end of sliding (the slip velocity along the slip direction reaching zero)
// are located roots; at the end of sliding the point sticks with its anchor where it stands,
// so the tangential spring starts relaxed and no energy is created. (Anchoring it behind the
// point, pre-stretched to carry mu_k F_n, would keep the force continuous but create
// (mu_k F_n)^2 / (2 K_t) of spring energy at every stick: the passivity test rejects that.)
// Mode changes happen only at roots or at control ticks, never inside the right-hand side.

#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

enum class ContactMode : std::uint8_t { kAir, kStick, kSlip };

struct ContactPointState {
  ContactMode mode = ContactMode::kAir;
  Eigen::Vector2d anchor_m = Eigen::Vector2d::Zero();         // ground point (x, y), sticking
  Eigen::Vector2d slip_direction = Eigen::Vector2d::UnitX();  // unit, sliding
};

struct ContactForce {
  Eigen::Vector3d force_W_n = Eigen::Vector3d::Zero();  // on the foot, world frame
  double normal_n = 0;
  double stick_margin_n = 1;  // mu_s F_n - |F_t| while sticking (slip root)
  double slip_speed_m_s = 1;  // velocity along the slip direction while sliding (stick root)
  double potential_energy_j = 0;
};

/// Force on a contact point at world position p and velocity v in the given mode, written
/// into out (the hot path: inline, no temporaries).
inline void CalcContactForce(const GroundParameters& g, const ContactPointState& s,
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

inline ContactForce CalcContactForce(const GroundParameters& g, const ContactPointState& s,
                                     const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& v_W_m_s) {
  ContactForce f;
  CalcContactForce(g, s, p_W_m, v_W_m_s, f);
  return f;
}

/// Mode changes: the new state of a point at p (velocity v, force f computed in its
/// previous mode).
ContactPointState Touchdown(const Eigen::Vector3d& p_W_m);
ContactPointState BreakAway(const ContactForce& f, const Eigen::Vector3d& v_W_m_s);
ContactPointState Stick(const Eigen::Vector3d& p_W_m);

/// On frictionless ground the static cone is a line: nothing can stick (a margin of exactly
/// zero at zero force would otherwise hold a point until the next check).
inline bool IsFrictionless(const GroundParameters& g) {
  return g.static_friction == 0.0;
}

/// How a contact point's two guards (RootLayout: its height and its stick/slip guard) crossed
/// zero in the step that ended at a located root: -1 fell through zero, +1 rose, 0 did not
/// cross. A commit at a servo sample has no crossings.
struct GuardCrossings {
  int height = 0;
  int stick_slip = 0;
};

/// The reset map of one contact point: the state it changes to, from its state s, its
/// position p and velocity v, the force f it feels in state s, and its guard crossings; none
/// if it keeps s. A point
///  - in the air touches down (sticks, anchored where it is) below the ground or when its
///    height fell through zero;
///  - on the ground lifts off above the ground or when its height rose through zero;
///  - sticking breaks away (slides against the force it held) when that force left the
///    static cone or its guard fell through zero, and at once on frictionless ground;
///  - sliding sticks again, anchored where it stands, when its slip velocity reversed or its
///    guard fell through zero, except on frictionless ground.
/// Every change changes the mode. One change per call: a point that touched down outside the
/// friction cone breaks away at the next call, with the force of its new mode. (Inline: every
/// commit calls it for every point.)
inline std::optional<ContactPointState> NextContactPointState(
    const ContactPointState& s, const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& v_W_m_s,
    const ContactForce& f, bool frictionless, GuardCrossings crossings = {}) {
  if (s.mode == ContactMode::kAir) {
    if (crossings.height < 0 || p_W_m.z() < 0.0) return Touchdown(p_W_m);
    return std::nullopt;
  }
  if (crossings.height > 0 || p_W_m.z() > 0.0) return ContactPointState{};
  const bool guard_fell = crossings.stick_slip < 0;
  if (s.mode == ContactMode::kStick && (guard_fell || f.stick_margin_n < 0.0 || frictionless)) {
    return BreakAway(f, v_W_m_s);
  }
  if (s.mode == ContactMode::kSlip && !frictionless && (guard_fell || f.slip_speed_m_s < 0.0)) {
    return Stick(p_W_m);
  }
  return std::nullopt;
}

}  // namespace kurmet::plant
