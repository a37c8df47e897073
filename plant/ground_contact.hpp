// Penalty ground contact at one point (Sec. 2.3.4, Table A.10), with stick and slip.
//
// A point below the ground (z < 0) feels a normal spring-damper that never pulls, and a
// tangential spring-damper to its anchor, the ground point it first touched. While the
// tangential force stays inside the static friction cone (mu_s F_n) the point sticks.
//
// Sliding: the thesis' simulator reset a sliding point's anchor to directly above the point
// (footnote, Sec. 2.5.2), which drops the tangential spring force to zero at every slip, so
// the friction actually transmitted depends on the step size and is neither mu_k F_n nor
// mu_s F_n. Here a sliding point instead feels exactly the Coulomb force mu_k F_n against its
// slip direction. When its slip velocity along that direction reaches zero (a located root)
// it sticks again, with the anchor placed where the tangential spring carries the same
// mu_k F_n: the friction force is continuous at slip -> stick and jumps from mu_s F_n to
// mu_k F_n only at break-away, as Coulomb's law says. Mode changes happen only at roots or
// at control ticks, never inside the right-hand side.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

enum class ContactMode : std::uint8_t { kAir, kStick, kSlip };

struct ContactPointState {
  ContactMode mode = ContactMode::kAir;
  Eigen::Vector2d anchor_m = Eigen::Vector2d::Zero();        // ground point (x, y), sticking
  Eigen::Vector2d slip_direction = Eigen::Vector2d::UnitX();  // unit, sliding
};

struct ContactForce {
  Eigen::Vector3d force_W_n = Eigen::Vector3d::Zero();  // on the foot, world frame
  double normal_n = 0;
  double stick_margin_n = 1;    // mu_s F_n - |F_t| while sticking (slip root)
  double slip_speed_m_s = 1;    // velocity along the slip direction while sliding (stick root)
  double potential_energy_j = 0;
};

/// Force on a contact point at world position p and velocity v in the given mode, written
/// into out (the hot path: no temporaries).
void CalcContactForce(const GroundParameters& g, const ContactPointState& s,
                      const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& v_W_m_s,
                      ContactForce& out);

inline ContactForce CalcContactForce(const GroundParameters& g, const ContactPointState& s,
                                     const Eigen::Vector3d& p_W_m,
                                     const Eigen::Vector3d& v_W_m_s) {
  ContactForce f;
  CalcContactForce(g, s, p_W_m, v_W_m_s, f);
  return f;
}

/// Mode changes. Each returns the new state of a point at (p, v) with force f computed in
/// its previous mode.
ContactPointState Touchdown(const Eigen::Vector3d& p_W_m);
ContactPointState BreakAway(const ContactForce& f, const Eigen::Vector3d& v_W_m_s);
ContactPointState Stick(const GroundParameters& g, const ContactPointState& sliding,
                        const ContactForce& f, const Eigen::Vector3d& p_W_m);

}  // namespace kurmet::plant
