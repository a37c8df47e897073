// Shared helpers for the plant tests: loading the nominal model with overrides, states at
// rest, and an independent (hand-written) rigid-body bookkeeping of the robot that the
// physics tests use for their expected values: the locked-leg robot, and the robot standing
// on its bent legs with the motors held (the drop test of Sec. 2.5.2). Nothing here calls the
// model's own kinematics, mass-matrix, energy, inertia or actuator code: it works from
// model.parameters and the frame conventions written in plant_model.hpp and Table 2.1.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"

namespace kurmet::plant::test {

/// A number as text with every digit of the double (for messages that name a value).
inline std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

inline std::shared_ptr<const PlantModel> LoadModel(const std::vector<std::string>& overrides = {}) {
  return std::make_shared<const PlantModel>(LoadPlantModel(DefaultPlantConfigPath(), overrides));
}

/// Appends b to a.
inline std::vector<std::string> Join(std::vector<std::string> a,
                                     const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Every dissipative element off: ground normal damper and friction, hardstop and joint-limit
/// damping, lossless gearbox, no motor damping, no back-EMF, no boom bearing friction.
/// The tangential ground spring-damper stays nominal but never acts: with zero friction a
/// point breaks away (mu_s F_n - |F_t| < 0 with the damper's trial force) the instant it
/// touches down and then slides with mu_k F_n = 0. (Zeroing that damper too would leave the
/// trial force exactly zero at touchdown, so the point would stick until the next tick and
/// drop its anchor spring's energy there.)
// Energy drift bound at the reference tolerance (rtol 1e-10), relative to the energy the drop
// exchanges: accumulated local errors of ~1e-10 per step over ~1e4 steps and the located
// contact events stay well below 1e-6.
constexpr double kEnergyDriftRel = 1e-6;
// Explicit Euler without event location is first order: halving the step halves the error,
// up to the O(h^2) terms and the touchdown / lift-off located only to within a step.
constexpr double kFirstOrderRatioMin = 0.4;
constexpr double kFirstOrderRatioMax = 0.6;

inline std::vector<std::string> NoDissipation() {
  return {"ground.normal_damping_n_s_m=0",     "ground.static_friction=0",
          "ground.kinetic_friction=0",         "usea.hardstop_damping_nm_s_rad2=0",
          "joint_limits.damping_nm_s_rad2=0",  "gearbox.forward_efficiency=1",
          "gearbox.backward_efficiency=1",     "motor.damping_nm_s_rad=0",
          "motor.back_emf_constant_v_s_rad=0", "boom.yaw_damping_nm_s_rad=0",
          "boom.pitch_damping_nm_s_rad=0"};
}

/// USEA direction by hand (Eq. 2.9 / 2.10): thighs +1, shanks -1.
inline double HandDirection(int actuator) {
  return (actuator == kRightThigh || actuator == kLeftThigh) ? 1.0 : -1.0;
}

/// Spring extension at which an unloaded USEA rests: K_s e = K_c (theta_p - e).
inline double HandUnloadedExtension(const UseaParameters& u) {
  const double theta_p = u.pretension_torque_nm / u.spring_stiffness_nm_rad;
  return u.hardstop_stiffness_nm_rad * theta_p /
         (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad);
}

/// A state with the given boom angles and leg joint angles, all rates zero, and every motor at
/// the angle where its USEA rests unloaded (so a motor with zero current stays still).
inline StateVector RestState(const PlantModel& m, double yaw_rad, double elevation_rad,
                             const std::array<double, 4>& leg_joints = {0, 0, 0, 0}) {
  StateVector y = StateVector::Zero();
  y[kBoomYaw] = yaw_rad;
  y[kBoomElevation] = elevation_rad;
  for (int j = 0; j < 4; ++j) y[kRightHip + j] = leg_joints[j];
  const double e = HandUnloadedExtension(m.parameters.usea);
  const double n = m.parameters.gearbox.ratio;
  const std::array<double, kNumActuators> link = {leg_joints[0], leg_joints[0] + leg_joints[1],
                                                  leg_joints[2], leg_joints[2] + leg_joints[3]};
  for (int a = 0; a < kNumActuators; ++a) {
    y[state_index::kMotorAngle + a] = n * (link[a] + HandDirection(a) * e);
  }
  return y;
}

// ---------------------------------------------------------------------------------------
// Hand bookkeeping of the robot with the legs at zero angles, in the boom frame B
// (origin at the pivot, x along the boom outward, y forward, z up when level).

struct HandBody {
  double mass_kg = 0;
  Eigen::Vector3d com_B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_com_B = Eigen::Matrix3d::Zero();
};

/// Tensor about the frame origin from the Table A.3 entries (products P_xy = ∫xy dm).
inline Eigen::Matrix3d HandTensor(const InertiaParam& i) {
  Eigen::Matrix3d t;
  t << i.xx, -i.xy, -i.xz, -i.xy, i.yy, -i.yz, -i.xz, -i.yz, i.zz;
  return t;
}

/// m (|r|^2 I - r r^T): the parallel-axis term.
inline Eigen::Matrix3d HandShift(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

/// A link given in its D-H frame (axes = columns of R in B, origin o in B).
inline HandBody HandLink(const Eigen::Matrix3d& R, const Eigen::Vector3d& o, double m,
                         const Vec3Param& com, const InertiaParam& inertia) {
  const Eigen::Vector3d c(com[0], com[1], com[2]);
  HandBody b;
  b.mass_kg = m;
  b.com_B = o + R * c;
  b.inertia_about_com_B = R * (HandTensor(inertia) - HandShift(m, c)) * R.transpose();
  return b;
}

inline Eigen::Matrix3d Columns(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                               const Eigen::Vector3d& z) {
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

/// The six massive bodies with the legs straight down (zero joint angles):
/// [0] boom2, [1] torso, [2] right thigh, [3] right shank, [4] left thigh, [5] left shank.
/// Frames (plant_model.hpp, Table 2.1):
///  - Boom2: x up, y towards the pivot (its COM is at y = -1 m), z backwards (pitch axis).
///  - Torso (pinned at theta_torso = 0): x up, y backwards, z along the boom outward, origin
///    pivot_to_torso_frame_m along the boom.
///  - Leg links: x along the link (down), z along the boom outward (joint axis), y forward;
///    hips at pivot_to_torso + zscrew -/+ hip_offset along the boom, knees thigh_length below.
inline std::array<HandBody, 6> HandBodiesLegsStraight(const PlantParameters& p) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  std::array<HandBody, 6> b;
  b[0] = HandLink(Columns(Z, -X, -Y), Eigen::Vector3d::Zero(), p.boom.boom2.mass_kg,
                  p.boom.boom2.com_m, p.boom.boom2.inertia_kg_m2);
  b[1] = HandLink(Columns(Z, -Y, X), p.boom.pivot_to_torso_frame_m * X, p.torso.link.mass_kg,
                  p.torso.link.com_m, p.torso.link.inertia_kg_m2);
  const Eigen::Matrix3d R_leg = Columns(-Z, Y, X);
  const double zscrew = p.boom.pivot_to_torso_frame_m + p.legs.zscrew_offset_m;
  const std::array<double, 2> hip_x = {zscrew - p.legs.hip_offset_m, zscrew + p.legs.hip_offset_m};
  for (int leg = 0; leg < 2; ++leg) {
    const Eigen::Vector3d hip = hip_x[leg] * X;
    const Eigen::Vector3d knee = hip - p.legs.thigh_length_m * Z;
    b[2 + 2 * leg] = HandLink(R_leg, hip, p.legs.thigh_mass_kg,
                              leg == 0 ? p.legs.right_thigh_com_m : p.legs.left_thigh_com_m,
                              p.legs.thigh_inertia_kg_m2);
    b[3 + 2 * leg] =
        HandLink(R_leg, knee, p.legs.shank.mass_kg, p.legs.shank.com_m, p.legs.shank.inertia_kg_m2);
  }
  return b;
}

/// The locked-leg robot as one rigid body: total mass, COM and inertia about the pivot, in B.
struct HandRigid {
  double mass_kg = 0;
  Eigen::Vector3d com_B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_pivot_B = Eigen::Matrix3d::Zero();
};

inline HandRigid HandLockedRobot(const PlantParameters& p) {
  HandRigid r;
  for (const HandBody& b : HandBodiesLegsStraight(p)) {
    r.mass_kg += b.mass_kg;
    r.com_B += b.mass_kg * b.com_B;
    r.inertia_about_pivot_B += b.inertia_about_com_B + HandShift(b.mass_kg, b.com_B);
  }
  r.com_B /= r.mass_kg;
  return r;
}

/// World position of a point given in B, for boom yaw 0 and elevation e
/// (R_WB = Ry(-e): positive elevation raises the boom end).
inline Eigen::Vector3d HandWorld(const PlantParameters& p, double elevation_rad,
                                 const Eigen::Vector3d& b) {
  const double c = std::cos(elevation_rad), s = std::sin(elevation_rad);
  return {c * b.x() - s * b.z(), b.y(), p.boom.pivot_height_m + s * b.x() + c * b.z()};
}

/// Foot contact points in B with the legs straight (Sec. 2.3.4: evenly on the arc of the
/// hemisphere in the shank x-y plane, lowest point at the shank tip).
inline std::vector<Eigen::Vector3d> HandFootPointsB(const PlantParameters& p) {
  std::vector<Eigen::Vector3d> pts;
  const double zscrew = p.boom.pivot_to_torso_frame_m + p.legs.zscrew_offset_m;
  const std::array<double, 2> hip_x = {zscrew - p.legs.hip_offset_m, zscrew + p.legs.hip_offset_m};
  const double r = p.foot.radius_m;
  const double centre_depth = p.legs.thigh_length_m + p.legs.shank_length_m - r;
  const int n = p.foot.contact_points;
  for (int leg = 0; leg < 2; ++leg) {
    for (int i = 0; i < n; ++i) {
      const double phi =
          n == 1 ? 0.0 : -p.foot.arc_half_angle_rad + 2.0 * p.foot.arc_half_angle_rad * i / (n - 1);
      pts.emplace_back(hip_x[leg], r * std::sin(phi), -(centre_depth + r * std::cos(phi)));
    }
  }
  return pts;
}

/// Net torque about the pitch axis (positive raises the boom) on the locked-leg robot at
/// elevation e from gravity and frictionless vertical ground springs at every foot point.
inline double HandPitchTorque(const PlantParameters& p, double elevation_rad) {
  const HandRigid r = HandLockedRobot(p);
  const Eigen::Vector3d com_W = HandWorld(p, elevation_rad, r.com_B);
  double torque = -r.mass_kg * p.gravity_m_s2 * com_W.x();
  for (const auto& b : HandFootPointsB(p)) {
    const Eigen::Vector3d w = HandWorld(p, elevation_rad, b);
    if (w.z() < 0.0) torque += p.ground.normal_stiffness_n_m * (-w.z()) * w.x();
  }
  return torque;
}

/// The elevation where HandPitchTorque vanishes, by bisection between level (feet just on the
/// ground, ground carries nothing) and a pose deep in the ground.
inline double HandStaticElevation(const PlantParameters& p) {
  double hi = 0.0;    // torque < 0 here: nothing carries the weight
  double lo = -0.05;  // feet 10 cm into the ground: torque > 0
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (HandPitchTorque(p, mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------------------------------
// Hand bookkeeping of the robot on bent legs: the held pose of the drop test (Sec. 2.5.2) and
// the robot standing on frictionless ground with its motors held, as a potential energy and a
// kinetic energy in five coordinates (the boom yaw held). drop_physics_test.cpp compares the
// simulator with its static equilibrium and its small oscillations.

/// Absolute link angles relative to the torso (Eq. 2.3-2.4), by actuator: right thigh
/// theta_t = theta_h, right shank theta_s = theta_h + theta_k, then the left leg's.
using HandLinkAngles = std::array<double, 4>;

/// Rotation about x_B, the axis every leg joint turns about.
inline Eigen::Matrix3d HandRx(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

/// The six bodies (as HandBodiesLegsStraight) and each foot's contact points, in B, with each
/// leg link turned about x_B by its absolute link angle (positive swings the foot forward).
struct HandBentLegs {
  std::array<HandBody, 6> bodies;
  std::array<std::vector<Eigen::Vector3d>, 2> foot_points_B;  // right, left
};

inline HandBentLegs HandBentLegsAt(const PlantParameters& p, const HandLinkAngles& link) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  HandBentLegs r;
  const auto straight = HandBodiesLegsStraight(p);
  r.bodies[0] = straight[0];  // boom2 and torso do not move with the legs
  r.bodies[1] = straight[1];
  const Eigen::Matrix3d R_leg = Columns(-Z, Y, X);  // a leg link's frame at zero angle
  const double zscrew = p.boom.pivot_to_torso_frame_m + p.legs.zscrew_offset_m;
  const std::array<double, 2> hip_x = {zscrew - p.legs.hip_offset_m, zscrew + p.legs.hip_offset_m};
  const double radius = p.foot.radius_m;
  const int n = p.foot.contact_points;
  for (int leg = 0; leg < 2; ++leg) {
    const Eigen::Matrix3d R_thigh = HandRx(link[2 * leg]) * R_leg;
    const Eigen::Matrix3d R_shank = HandRx(link[2 * leg + 1]) * R_leg;
    const Eigen::Vector3d hip = hip_x[leg] * X;
    const Eigen::Vector3d knee = hip + p.legs.thigh_length_m * R_thigh.col(0);
    r.bodies[2 + 2 * leg] = HandLink(R_thigh, hip, p.legs.thigh_mass_kg,
                                     leg == 0 ? p.legs.right_thigh_com_m : p.legs.left_thigh_com_m,
                                     p.legs.thigh_inertia_kg_m2);
    r.bodies[3 + 2 * leg] = HandLink(R_shank, knee, p.legs.shank.mass_kg, p.legs.shank.com_m,
                                     p.legs.shank.inertia_kg_m2);
    // Sec. 2.3.4: points evenly on the foot's arc in the shank x-y plane, the foot's centre on
    // the shank axis one radius short of the shank's end.
    const Eigen::Vector3d centre = knee + (p.legs.shank_length_m - radius) * R_shank.col(0);
    for (int i = 0; i < n; ++i) {
      const double phi =
          n == 1 ? 0.0 : -p.foot.arc_half_angle_rad + 2.0 * p.foot.arc_half_angle_rad * i / (n - 1);
      r.foot_points_B[leg].push_back(
          centre + radius * (std::cos(phi) * R_shank.col(0) + std::sin(phi) * R_shank.col(1)));
    }
  }
  return r;
}

/// The motor position loop at rest, seen from the link: a steady load tau (link side) needs
/// the current tau / (n k_t) through a lossless gear (the gear loses nothing at standstill,
/// ARCHITECTURE.md §5), i.e. a motor-side error tau / (n k_t K_p): a torsion spring of
/// n^2 k_t K_p (5258 N m/rad) in series with the USEA spring.
inline double HandPositionLoopStiffness(const PlantParameters& p) {
  const double n = p.gearbox.ratio;
  return n * n * p.motor.torque_constant_nm_a * p.position_loop.proportional_gain_a_rad;
}

/// The static USEA spring extension (in the loading direction) that carries link torque tau:
/// Eq. 2.9-2.10 at rest. Above the pretension the spring alone carries the load,
/// K_s e = direction tau; below it the pretensioned hardstop is engaged and
/// K_s e - K_c (theta_p - e) = direction tau, theta_p = tau_p / K_s.
inline double HandStaticExtension(const UseaParameters& u, double direction, double tau_nm) {
  const double loading = direction * tau_nm;
  if (loading >= u.pretension_torque_nm) return loading / u.spring_stiffness_nm_rad;
  const double theta_p = u.pretension_torque_nm / u.spring_stiffness_nm_rad;
  return (loading + u.hardstop_stiffness_nm_rad * theta_p) /
         (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad);
}

/// Potential energy of the four leg links in gravity with the boom at elevation_rad.
inline double HandLegGravityPotential(const PlantParameters& p, double elevation_rad,
                                      const HandLinkAngles& link) {
  const HandBentLegs legs = HandBentLegsAt(p, link);
  double v = 0;
  for (int b = 2; b < 6; ++b) {
    v += legs.bodies[b].mass_kg * p.gravity_m_s2 *
         HandWorld(p, elevation_rad, legs.bodies[b].com_B).z();
  }
  return v;
}

/// The link torques that hold the legs still in gravity with the boom held: each USEA acts on
/// its own link angle relative to the torso (Eq. 2.1-2.2 written in link angles), so
/// tau_a = dV_g / d(theta_a). Central differences with a 1e-6 rad step: truncation
/// ~1e-12 of the ~1 N m torques, round-off ~eps V_g / 1e-6 ~ 1e-9 N m.
inline std::array<double, 4> HandHoldingTorques(const PlantParameters& p, double elevation_rad,
                                                const HandLinkAngles& link) {
  constexpr double kStep_rad = 1e-6;
  std::array<double, 4> tau{};
  for (int a = 0; a < 4; ++a) {
    HandLinkAngles up = link, down = link;
    up[a] += kStep_rad;
    down[a] -= kStep_rad;
    tau[a] = (HandLegGravityPotential(p, elevation_rad, up) -
              HandLegGravityPotential(p, elevation_rad, down)) /
             (2.0 * kStep_rad);
  }
  return tau;
}

/// The held pose of the drop test (Sec. 2.5.2): the torso held at torso_height_m, both legs
/// at theta_t = thigh_rad and theta_s = shank_rad, each USEA statically loaded with the torque
/// that holds its link, each motor where that puts it and its setpoint where the position loop
/// holds it (its steady error tau / (n k_t K_p) ahead, see HandPositionLoopStiffness).
struct HandHold {
  double elevation_rad = 0;
  HandLinkAngles link_rad{};
  std::array<double, 4> link_torque_nm{};
  std::array<double, 4> extension_rad{};       // in each USEA's loading direction
  std::array<double, 4> motor_rad{};           // motor side
  std::array<double, 4> motor_setpoint_rad{};  // motor side
};

inline HandHold HandHeldPose(const PlantParameters& p, double torso_height_m, double thigh_rad,
                             double shank_rad) {
  HandHold h;
  // Eq. C.1 with the torso centre at L + l/2 from the pivot (NOTES.md: L = 2.08 m).
  const double radius = p.boom.pivot_to_torso_frame_m + 0.5 * p.torso.width_m;
  h.elevation_rad = std::asin((torso_height_m - p.boom.pivot_height_m) / radius);
  h.link_rad = {thigh_rad, shank_rad, thigh_rad, shank_rad};
  h.link_torque_nm = HandHoldingTorques(p, h.elevation_rad, h.link_rad);
  const double n = p.gearbox.ratio;
  for (int a = 0; a < 4; ++a) {
    const double d = HandDirection(a);
    h.extension_rad[a] = HandStaticExtension(p.usea, d, h.link_torque_nm[a]);
    // Eq. 2.9-2.10: the extension is direction * (theta_m / n - theta_link).
    h.motor_rad[a] = n * (h.link_rad[a] + d * h.extension_rad[a]);
    h.motor_setpoint_rad[a] =
        h.motor_rad[a] + n * h.link_torque_nm[a] / HandPositionLoopStiffness(p);
  }
  return h;
}

/// Coordinates of the standing robot with the boom yaw held: [boom elevation, the four link
/// angles of HandLinkAngles].
using HandStanceVector = Eigen::Matrix<double, 5, 1>;
using HandStanceMatrix = Eigen::Matrix<double, 5, 5>;

/// The robot standing on frictionless ground, every motor held by its position loop at a
/// fixed setpoint. Frictionless, the ground pushes only vertically, so the potential energy
///   V = sum_bodies m g z_com + sum_USEAs 1/2 K (setpoint / n - theta_link)^2
///       + sum_points below the ground 1/2 K_g,n z^2
/// decides the statics, K being the USEA spring in series with the position loop
/// (HandPositionLoopStiffness). That USEA term holds while every USEA is loaded past its
/// pretension (the hardstop disengaged: SpringRegionMargin > 0). The kinetic energy gives the
/// mass matrix. Derivatives are central differences of exact hand formulas; each step is
/// justified where it is taken.
struct HandStance {
  PlantParameters p;
  std::array<double, 4> motor_setpoint_rad{};

  static HandLinkAngles Links(const HandStanceVector& x) { return {x[1], x[2], x[3], x[4]}; }

  double SeriesStiffness() const {
    const double ks = p.usea.spring_stiffness_nm_rad, kp = HandPositionLoopStiffness(p);
    return ks * kp / (ks + kp);
  }

  /// USEA link torque (positive = counter-clockwise on the link) at x.
  double LinkTorque(const HandStanceVector& x, int a) const {
    return SeriesStiffness() * (motor_setpoint_rad[a] / p.gearbox.ratio - x[1 + a]);
  }

  /// Where the position loop holds motor a (motor side) against that torque.
  double MotorAngle(const HandStanceVector& x, int a) const {
    return motor_setpoint_rad[a] -
           p.gearbox.ratio * LinkTorque(x, a) / HandPositionLoopStiffness(p);
  }

  /// USEA spring extension (loading direction, Eq. 2.9-2.10) at x.
  double Extension(const HandStanceVector& x, int a) const {
    return HandDirection(a) * (MotorAngle(x, a) / p.gearbox.ratio - x[1 + a]);
  }

  /// Smallest loading beyond the pretension, direction * tau - tau_p, over the four USEAs.
  double SpringRegionMargin(const HandStanceVector& x) const {
    double margin = 1e9;
    for (int a = 0; a < 4; ++a) {
      margin = std::min(margin, HandDirection(a) * LinkTorque(x, a) - p.usea.pretension_torque_nm);
    }
    return margin;
  }

  /// Distance of the contact point nearest the ground surface, above or below it.
  double ContactClearance(const HandStanceVector& x) const {
    const HandBentLegs legs = HandBentLegsAt(p, Links(x));
    double clearance = 1e9;
    for (const auto& foot : legs.foot_points_B) {
      for (const auto& pt : foot) {
        clearance = std::min(clearance, std::abs(HandWorld(p, x[0], pt).z()));
      }
    }
    return clearance;
  }

  /// Contact points below the ground.
  int PointsOnTheGround(const HandStanceVector& x) const {
    const HandBentLegs legs = HandBentLegsAt(p, Links(x));
    int count = 0;
    for (const auto& foot : legs.foot_points_B) {
      for (const auto& pt : foot) count += HandWorld(p, x[0], pt).z() < 0.0 ? 1 : 0;
    }
    return count;
  }

  double Potential(const HandStanceVector& x) const {
    const HandBentLegs legs = HandBentLegsAt(p, Links(x));
    double v = 0;
    for (const HandBody& b : legs.bodies) {
      v += b.mass_kg * p.gravity_m_s2 * HandWorld(p, x[0], b.com_B).z();
    }
    const double k = SeriesStiffness();
    for (int a = 0; a < 4; ++a) {
      const double d = motor_setpoint_rad[a] / p.gearbox.ratio - x[1 + a];
      v += 0.5 * k * d * d;
    }
    for (const auto& foot : legs.foot_points_B) {
      for (const auto& pt : foot) {
        const double z = HandWorld(p, x[0], pt).z();
        if (z < 0.0) v += 0.5 * p.ground.normal_stiffness_n_m * z * z;
      }
    }
    return v;
  }

  /// dV/dx by central differences, step 1e-6 rad: truncation h^2 V''' / 6 ~ 1e-7 N m for the
  /// elevation (V''' ~ K_g,n r^3 ~ 1e6 N m), round-off ~eps V / h ~ 3e-8 N m.
  HandStanceVector Gradient(const HandStanceVector& x) const {
    constexpr double kStep_rad = 1e-6;
    HandStanceVector g;
    for (int i = 0; i < 5; ++i) {
      HandStanceVector up = x, down = x;
      up[i] += kStep_rad;
      down[i] -= kStep_rad;
      g[i] = (Potential(up) - Potential(down)) / (2.0 * kStep_rad);
    }
    return g;
  }

  /// The Hessian of V by second differences, step 2e-5 rad. The ground term is piecewise
  /// quadratic, so the differences are exact up to round-off (~4 eps V / h^2 ~ 2e-4 N m/rad,
  /// against entries of 30 N m/rad and more) as long as no contact point crosses the surface
  /// within the stencil: it moves a point by at most 2.3 m * 2e-5 rad = 0.05 mm, so callers
  /// need ContactClearance above that.
  HandStanceMatrix Stiffness(const HandStanceVector& x) const {
    constexpr double h = 2e-5;
    HandStanceMatrix k;
    const double v0 = Potential(x);
    for (int i = 0; i < 5; ++i) {
      HandStanceVector up = x, down = x;
      up[i] += h;
      down[i] -= h;
      k(i, i) = (Potential(up) - 2.0 * v0 + Potential(down)) / (h * h);
      for (int j = 0; j < i; ++j) {
        HandStanceVector pp = x, pm = x, mp = x, mm = x;
        pp[i] += h, pp[j] += h;
        pm[i] += h, pm[j] -= h;
        mp[i] -= h, mp[j] += h;
        mm[i] -= h, mm[j] -= h;
        k(i, j) = k(j, i) =
            (Potential(pp) - Potential(pm) - Potential(mp) + Potential(mm)) / (4.0 * h * h);
      }
    }
    return k;
  }

  /// The kinetic energy T = 1/2 x'^T M x' summed over the bodies: 1/2 m |v_com|^2 with v_com
  /// the world velocity of each centre of mass (its Jacobian by central differences of
  /// HandWorld, step 1e-6 rad: error ~1e-10 of the 2 m lever arms), plus 1/2 w^T I_com w with
  /// the angular velocity in B: -elevation' about y_B for every body (R_WB = Ry(-elevation))
  /// plus each leg link's own link rate about x_B. The motors are taken as held still.
  HandStanceMatrix MassMatrix(const HandStanceVector& x) const {
    constexpr double kStep_rad = 1e-6;
    const auto coms = [&](const HandStanceVector& at) {
      const HandBentLegs legs = HandBentLegsAt(p, Links(at));
      std::array<Eigen::Vector3d, 6> c;
      for (int b = 0; b < 6; ++b) c[b] = HandWorld(p, at[0], legs.bodies[b].com_B);
      return c;
    };
    std::array<Eigen::Matrix<double, 3, 5>, 6> jv;
    for (int i = 0; i < 5; ++i) {
      HandStanceVector up = x, down = x;
      up[i] += kStep_rad;
      down[i] -= kStep_rad;
      const auto cu = coms(up), cd = coms(down);
      for (int b = 0; b < 6; ++b) jv[b].col(i) = (cu[b] - cd[b]) / (2.0 * kStep_rad);
    }
    const HandBentLegs legs = HandBentLegsAt(p, Links(x));
    HandStanceMatrix m = HandStanceMatrix::Zero();
    for (int b = 0; b < 6; ++b) {
      Eigen::Matrix<double, 3, 5> jw = Eigen::Matrix<double, 3, 5>::Zero();
      jw(1, 0) = -1.0;
      if (b >= 2) jw(0, b - 1) = 1.0;  // bodies 2..5 are the links of coordinates 1..4
      m += legs.bodies[b].mass_kg * jv[b].transpose() * jv[b] +
           jw.transpose() * legs.bodies[b].inertia_about_com_B * jw;
    }
    return m;
  }

  /// The minimum of V near guess: Newton's method on the gradient, its Jacobian by central
  /// differences of Gradient with a 1e-6 rad step (errors ~0.1 N m/rad: enough for a Newton
  /// step, and the whole stencil moves a foot point by <5 um, so it keeps its side of the
  /// surface unless it sits within 5 um of it), halving a step that does not lower V.
  HandStanceVector Equilibrium(HandStanceVector x) const {
    constexpr double kStep_rad = 1e-6;
    for (int it = 0; it < 100; ++it) {
      const HandStanceVector g = Gradient(x);
      HandStanceMatrix jacobian;
      for (int i = 0; i < 5; ++i) {
        HandStanceVector up = x, down = x;
        up[i] += kStep_rad;
        down[i] -= kStep_rad;
        jacobian.col(i) = (Gradient(up) - Gradient(down)) / (2.0 * kStep_rad);
      }
      const Eigen::LDLT<HandStanceMatrix> ldlt(0.5 * (jacobian + jacobian.transpose()));
      HandStanceVector step = -ldlt.solve(g);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(step.dot(g) < 0.0)) {
        step = -1e-5 * g;  // not convex here: a small step downhill
      }
      const double v0 = Potential(x);
      for (int half = 0; half < 40 && !(Potential(x + step) <= v0); ++half) step *= 0.5;
      x += step;
      if (step.cwiseAbs().maxCoeff() < 1e-12) break;
    }
    return x;
  }
};

/// The small oscillations of the stance about x: the eigenpairs of K v = w^2 M v, lowest
/// first (Eigen's generalised self-adjoint solver; M is positive definite).
struct HandModes {
  Eigen::Matrix<double, 5, 1> angular_frequency_rad_s;
  HandStanceMatrix shapes;                            // columns
  Eigen::Matrix<double, 5, 1> pitch_energy_fraction;  // the boom pitch's share of T
};

inline HandModes HandStanceModes(const HandStance& stance, const HandStanceVector& x) {
  const HandStanceMatrix k = stance.Stiffness(x), m = stance.MassMatrix(x);
  const Eigen::GeneralizedSelfAdjointEigenSolver<HandStanceMatrix> solver(0.5 * (k + k.transpose()),
                                                                          m);
  HandModes modes;
  modes.shapes = solver.eigenvectors();
  for (int i = 0; i < 5; ++i) {
    modes.angular_frequency_rad_s[i] = std::sqrt(std::max(0.0, solver.eigenvalues()[i]));
    const HandStanceVector v = modes.shapes.col(i);
    modes.pitch_energy_fraction[i] = v[0] * v[0] * m(0, 0) / v.dot(m * v);
  }
  return modes;
}

/// Where x(t) crosses zero inside [t0, t0 + dt], from the values and slopes at both ends
/// (cubic Hermite interpolation, error O(dt^4 x^(4))); the crossing must be bracketed.
inline double HermiteZeroCrossing(double t0, double dt, double x0, double v0, double x1,
                                  double v1) {
  double s = x0 / (x0 - x1);  // linear estimate, in [0, 1]
  for (int it = 0; it < 30; ++it) {
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s,
                 h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1, d01 = -6 * s * s + 6 * s,
                 d11 = 3 * s * s - 2 * s;
    const double f = h00 * x0 + h10 * dt * v0 + h01 * x1 + h11 * dt * v1;
    const double df = d00 * x0 + d10 * dt * v0 + d01 * x1 + d11 * dt * v1;
    if (df == 0.0) break;
    s -= f / df;
  }
  return t0 + s * dt;
}

}  // namespace kurmet::plant::test
