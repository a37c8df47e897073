// Shared helpers for the plant tests: loading the nominal model with overrides, states at
// rest, and an independent (hand-written) rigid-body bookkeeping of the locked-leg robot that
// the physics tests use for their expected values. Nothing here calls the model's own
// mass-matrix, energy or inertia code: it works from model.parameters and the frame
// conventions written in plant_model.hpp and Table 2.1.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"

namespace kurmet::plant::test {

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
