#include "plant/plant_dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "plant/dc_motor.hpp"
#include "plant/gearbox.hpp"
#include "plant/joint_limits.hpp"
#include "plant/rotations.hpp"

namespace kurmet::plant {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector6d RevoluteAxis(const Vector3d& axis_W, const Vector3d& point_W) {
  Vector6d s;
  s << axis_W, point_W.cross(axis_W);
  return s;
}

/// R * Rz(angle) without forming Rz: only the first two columns mix.
Matrix3d PostRotZ(const Matrix3d& R, double angle) {
  const double c = std::cos(angle), sn = std::sin(angle);
  Matrix3d out;
  out.col(0) = c * R.col(0) + sn * R.col(1);
  out.col(1) = -sn * R.col(0) + c * R.col(1);
  out.col(2) = R.col(2);
  return out;
}

/// Spatial motion cross product v x m.
Vector6d CrossMotion(const Vector6d& v, const Vector6d& m) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(m.head<3>());
  r.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return r;
}

/// Spatial force cross product v x* f.
Vector6d CrossForce(const Vector6d& v, const Vector6d& f) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  r.tail<3>() = v.head<3>().cross(f.tail<3>());
  return r;
}

constexpr std::array<int, kNumLegs> kHipJoint = {kRightHip, kLeftHip};
constexpr std::array<int, kNumLegs> kKneeJoint = {kRightKnee, kLeftKnee};
constexpr std::array<int, kNumLegs> kThighActuator = {kRightThigh, kLeftThigh};
constexpr std::array<int, kNumLegs> kShankActuator = {kRightShank, kLeftShank};

}  // namespace

HybridState InitialHybridState(const PlantModel& model) {
  HybridState h;
  h.contact.assign(model.num_contact_points, ContactPointState{});
  return h;
}

void LinkAngles(const StateVector& y, std::array<double, kNumActuators>& angle,
                std::array<double, kNumActuators>& rate) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    angle[kThighActuator[leg]] = y[state_index::kJointAngle + h];
    rate[kThighActuator[leg]] = y[state_index::kJointRate + h];
    angle[kShankActuator[leg]] = y[state_index::kJointAngle + h] + y[state_index::kJointAngle + k];
    rate[kShankActuator[leg]] = y[state_index::kJointRate + h] + y[state_index::kJointRate + k];
  }
}

void CalcKinematics(const PlantModel& model, const StateVector& y, Kinematics& kin,
                    const HybridState* hybrid) {
  const auto& legs = model.parameters.legs;
  kin.R_WB = RotZ(y[kBoomYaw]) * RotY(-y[kBoomElevation]);
  const Matrix3d& R_WB = kin.R_WB;

  // Boom joints turn about axes through the pivot (the origin of B): yaw about world z,
  // elevation about -y of the yaw frame (= -y of B).
  kin.R_B_body[kBoomYaw] = Matrix3d::Identity();
  kin.p_B_body[kBoomYaw].setZero();
  kin.axis_B[kBoomYaw] << R_WB.row(2).transpose(), 0, 0, 0;
  kin.R_B_body[kBoomElevation] = Matrix3d::Identity();
  kin.p_B_body[kBoomElevation].setZero();
  kin.axis_B[kBoomElevation] << 0, -1, 0, 0, 0, 0;

  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    const Vector3d hip(model.hip_x_B_m[leg], 0, 0);
    const Matrix3d R_thigh = PostRotZ(model.R_B_zscrew, y[h]);
    const Vector3d knee = hip + R_thigh.col(0) * legs.thigh_length_m;
    kin.R_B_body[h] = R_thigh;
    kin.p_B_body[h] = hip;
    kin.axis_B[h] = RevoluteAxis(Vector3d::UnitX(), hip);
    kin.R_B_body[k] = PostRotZ(R_thigh, y[k]);
    kin.p_B_body[k] = knee;
    kin.axis_B[k] = RevoluteAxis(Vector3d::UnitX(), knee);
  }

  for (int j = 0; j < kNumJoints; ++j) {
    const int p = model.parent[j];
    kin.velocity_B[j] = (p < 0 ? Vector6d::Zero() : kin.velocity_B[p]) +
                        kin.axis_B[j] * y[state_index::kJointRate + j];
  }

  const int per_foot = model.parameters.foot.contact_points;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int k = kKneeJoint[leg];
    const Matrix3d& R = kin.R_B_body[k];
    const Vector6d& v = kin.velocity_B[k];
    for (int i = 0; i < per_foot; ++i) {
      const int c = leg * per_foot + i;
      // Foot points lie in the shank x-y plane.
      const Eigen::Vector3d& local = model.foot_points_shank_m[i];
      const Vector3d p = kin.p_B_body[k] + local.x() * R.col(0) + local.y() * R.col(1);
      kin.p_B_point[c] = p;
      kin.p_W_point[c] = model.pivot_W_m + R_WB * p;
      if (hybrid == nullptr || hybrid->contact[c].mode != ContactMode::kAir) {
        kin.v_W_point[c] = R_WB * (v.tail<3>() + v.head<3>().cross(p));
      }
    }
  }
}

Vector6d SolveMassMatrix(const Matrix6d& M, const Vector6d& b) {
  using Eigen::Matrix2d;
  using Eigen::Vector2d;
  const Matrix2d A = M.topLeftCorner<2, 2>();
  const Eigen::Matrix<double, 2, 2> Br = M.block<2, 2>(0, 2), Bl = M.block<2, 2>(0, 4);
  const Matrix2d Lr_inv = M.block<2, 2>(2, 2).inverse(), Ll_inv = M.block<2, 2>(4, 4).inverse();
  const Vector2d br = b.segment<2>(2), bl = b.segment<2>(4);
  const Matrix2d Br_Lr = Br * Lr_inv, Bl_Ll = Bl * Ll_inv;
  const Matrix2d schur = A - Br_Lr * Br.transpose() - Bl_Ll * Bl.transpose();
  Vector6d x;
  x.head<2>() = schur.inverse() * (b.head<2>() - Br_Lr * br - Bl_Ll * bl);
  x.segment<2>(2) = Lr_inv * (br - Br.transpose() * x.head<2>());
  x.segment<2>(4) = Ll_inv * (bl - Bl.transpose() * x.head<2>());
  return x;
}

void CalcForces(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                const StateVector& y, PlantEvaluation& eval) {
  const PlantParameters& p = model.parameters;
  CalcKinematics(model, y, eval.kinematics, &hybrid);
  LinkAngles(y, eval.link_angle_rad, eval.link_rate_rad_s);

  // Actuators: USEA torque on each link, motor current and gearbox reaction.
  for (int a = 0; a < kNumActuators; ++a) {
    const double motor_angle = y[state_index::kMotorAngle + a];
    const double motor_rate = y[state_index::kMotorRate + a];
    eval.usea[a] = CalcUseaTorques(p.usea, p.gearbox.ratio, kUseaDirection[a],
                                   eval.link_angle_rad[a], eval.link_rate_rad_s[a], motor_angle,
                                   motor_rate);
    eval.armature_current_a[a] =
        ArmatureCurrent(p.motor, p.supply, input.commanded_current_a[a], motor_rate);
    eval.gearbox_torque_nm[a] =
        GearboxInputTorque(p.gearbox, eval.usea[a].link_torque_nm, motor_rate);
    eval.motor_acceleration_rad_s2[a] = MotorAcceleration(p.motor, eval.armature_current_a[a],
                                                          motor_rate, eval.gearbox_torque_nm[a]);
  }

  // Generalised forces. Parallel actuation (Eq. 2.1-2.2): both actuators act relative to
  // the torso, so the hip coordinate feels thigh + shank torque, the knee the shank torque.
  Vector6d& Q = eval.generalized_force;
  Q.setZero();
  Q[kBoomYaw] = -p.boom.yaw_damping_nm_s_rad * y[state_index::kJointRate + kBoomYaw];
  Q[kBoomElevation] =
      -p.boom.pitch_damping_nm_s_rad * y[state_index::kJointRate + kBoomElevation];
  const auto& lim = p.joint_limits;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    const double tau_t = eval.usea[kThighActuator[leg]].link_torque_nm;
    const double tau_s = eval.usea[kShankActuator[leg]].link_torque_nm;
    const auto hip_limit =
        CalcJointLimitTorque(y[h], y[state_index::kJointRate + h], lim.hip_min_rad,
                             lim.hip_max_rad, lim.stiffness_nm_rad, lim.damping_nm_s_rad2);
    const auto knee_limit =
        CalcJointLimitTorque(y[k], y[state_index::kJointRate + k], lim.knee_min_rad,
                             lim.knee_max_rad, lim.stiffness_nm_rad, lim.damping_nm_s_rad2);
    eval.joint_limit_torque_nm[h] = hip_limit.torque_nm;
    eval.joint_limit_torque_nm[k] = knee_limit.torque_nm;
    Q[h] += tau_t + tau_s + hip_limit.torque_nm;
    Q[k] += tau_s + knee_limit.torque_nm;
  }

  // Ground contact at every foot point.
  const int per_foot = p.foot.contact_points;
  const Kinematics& kin = eval.kinematics;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    eval.foot_force_W_n[leg].setZero();
    for (int i = 0; i < per_foot; ++i) {
      const int c = leg * per_foot + i;
      ContactForce& f = eval.contact[c];
      if (hybrid.contact[c].mode == ContactMode::kAir) {
        f.force_W_n.setZero();
        f.normal_n = 0;
        f.potential_energy_j = 0;
        continue;
      }
      CalcContactForce(p.ground, hybrid.contact[c], kin.p_W_point[c], kin.v_W_point[c], f);
      eval.foot_force_W_n[leg] += f.force_W_n;
    }
  }
}

SpatialInertia SpatialInertia::Of(const BodyInertia& b, const Matrix3d& R, const Vector3d& o) {
  SpatialInertia I;
  if (b.mass_kg == 0.0) return I;
  const Vector3d c = o + R * b.com_m;
  I.mass_kg = b.mass_kg;
  I.first_moment_kg_m = b.mass_kg * c;
  I.rotational_kg_m2 = R * b.inertia_about_com_kg_m2 * R.transpose() +
                       b.mass_kg * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  return I;
}

Vector6d SpatialInertia::operator*(const Vector6d& v) const {
  const auto w = v.head<3>();
  const auto vo = v.tail<3>();
  Vector6d f;
  f.head<3>() = rotational_kg_m2 * w + first_moment_kg_m.cross(vo);
  f.tail<3>() = mass_kg * vo - first_moment_kg_m.cross(w);
  return f;
}

SpatialInertia& SpatialInertia::operator+=(const SpatialInertia& o) {
  mass_kg += o.mass_kg;
  first_moment_kg_m += o.first_moment_kg_m;
  rotational_kg_m2 += o.rotational_kg_m2;
  return *this;
}

void CalcBodyInertias(const PlantModel& model, const Kinematics& kin,
                      std::array<SpatialInertia, kNumJoints>& inertia_W) {
  for (int j = 0; j < kNumJoints; ++j) {
    inertia_W[j] = SpatialInertia::Of(model.body[j], kin.R_B_body[j], kin.p_B_body[j]);
  }
}

void CalcMassMatrix(const PlantModel& model, const Kinematics& kin,
                    const std::array<SpatialInertia, kNumJoints>& inertia_W, Matrix6d& M) {
  // Composite-rigid-body algorithm; joints on different legs do not couple (zero entries).
  std::array<SpatialInertia, kNumJoints> composite = inertia_W;
  for (int j = kNumJoints - 1; j >= 0; --j) {
    if (model.parent[j] >= 0) composite[model.parent[j]] += composite[j];
  }
  M.setZero();
  for (int i = 0; i < kNumJoints; ++i) {
    const Vector6d F = composite[i] * kin.axis_B[i];
    M(i, i) = kin.axis_B[i].dot(F);
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) {
      M(i, j) = M(j, i) = kin.axis_B[j].dot(F);
    }
  }
}

Vector6d CalcBiasForces(const PlantModel& model, const Kinematics& kin,
                        const std::array<SpatialInertia, kNumJoints>& inertia_W,
                        const StateVector& y,
                        const std::array<Vector6d, kNumJoints>& external_force_W) {
  // Recursive Newton-Euler with q'' = 0; gravity as a fictitious upward acceleration of the
  // base (world +z, expressed in B).
  Vector6d base_acceleration;
  base_acceleration << 0, 0, 0, model.parameters.gravity_m_s2 * kin.R_WB.row(2).transpose();
  std::array<Vector6d, kNumJoints> f;
  std::array<Vector6d, kNumJoints> acc;
  for (int j = 0; j < kNumJoints; ++j) {
    const int p = model.parent[j];
    const Vector6d& v = kin.velocity_B[j];
    acc[j] = (p < 0 ? base_acceleration : acc[p]) +
             CrossMotion(v, kin.axis_B[j] * y[state_index::kJointRate + j]);
    const SpatialInertia& I = inertia_W[j];
    f[j] = I * acc[j] + CrossForce(v, I * v) - external_force_W[j];
  }
  Vector6d h;
  for (int j = kNumJoints - 1; j >= 0; --j) {
    h[j] = kin.axis_B[j].dot(f[j]);
    if (model.parent[j] >= 0) f[model.parent[j]] += f[j];
  }
  return h;
}

void EvaluatePlant(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                   const StateVector& y, PlantEvaluation& eval) {
  CalcForces(model, hybrid, input, y, eval);
  CalcAccelerations(model, hybrid, y, eval);
}

void CalcAccelerations(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                       PlantEvaluation& eval) {
  const Kinematics& kin = eval.kinematics;

  // Contact forces act on the shanks: spatial force [p x F; F] about the pivot, in B.
  std::array<Vector6d, kNumJoints> external;
  for (auto& e : external) e.setZero();
  const int per_foot = model.parameters.foot.contact_points;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Vector6d& e = external[kKneeJoint[leg]];
    for (int i = 0; i < per_foot; ++i) {
      const int c = leg * per_foot + i;
      if (hybrid.contact[c].mode == ContactMode::kAir) continue;
      const Vector3d F = kin.R_WB.transpose() * eval.contact[c].force_W_n;
      e.head<3>() += kin.p_B_point[c].cross(F);
      e.tail<3>() += F;
    }
  }

  std::array<SpatialInertia, kNumJoints> inertia_W;
  CalcBodyInertias(model, kin, inertia_W);
  Matrix6d M;
  CalcMassMatrix(model, kin, inertia_W, M);
  Vector6d rhs = eval.generalized_force - CalcBiasForces(model, kin, inertia_W, y, external);
  // Locked joints (fixtures) keep zero acceleration.
  for (int j = 0; j < kNumJoints; ++j) {
    if (!hybrid.joint_locked[j]) continue;
    M.row(j).setZero();
    M.col(j).setZero();
    M(j, j) = 1.0;
    rhs[j] = 0.0;
  }
  eval.joint_acceleration = SolveMassMatrix(M, rhs);
}

void CalcDerivatives(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                     const StateVector& y, PlantEvaluation& eval, StateVector& ydot) {
  EvaluatePlant(model, hybrid, input, y, eval);
  DerivativesFromEvaluation(y, eval, ydot);
}

void DerivativesFromEvaluation(const StateVector& y, const PlantEvaluation& eval,
                               StateVector& ydot) {
  ydot.segment<kNumJoints>(state_index::kJointAngle) =
      y.segment<kNumJoints>(state_index::kJointRate);
  ydot.segment<kNumJoints>(state_index::kJointRate) = eval.joint_acceleration;
  ydot.segment<kNumActuators>(state_index::kMotorAngle) =
      y.segment<kNumActuators>(state_index::kMotorRate);
  for (int a = 0; a < kNumActuators; ++a) {
    ydot[state_index::kMotorRate + a] = eval.motor_acceleration_rad_s2[a];
  }
}

void CalcRoots(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
               const StateVector& y, PlantEvaluation& eval, double* g) {
  CalcForces(model, hybrid, input, y, eval);
  RootsFromEvaluation(model, hybrid, y, eval, g);
}

void RootsFromEvaluation(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                         const PlantEvaluation& eval, double* g) {
  int r = 0;
  for (int c = 0; c < model.num_contact_points; ++c) {
    g[r++] = eval.kinematics.p_W_point[c].z();
    switch (hybrid.contact[c].mode) {
      case ContactMode::kAir: g[r++] = 1.0; break;
      case ContactMode::kStick: g[r++] = eval.contact[c].stick_margin_n; break;
      case ContactMode::kSlip: g[r++] = eval.contact[c].slip_speed_m_s; break;
    }
  }
  for (int a = 0; a < kNumActuators; ++a) g[r++] = eval.usea[a].hardstop_gap_rad;
  const auto& lim = model.parameters.joint_limits;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double hip = y[kHipJoint[leg]], knee = y[kKneeJoint[leg]];
    g[r++] = hip - lim.hip_min_rad;
    g[r++] = lim.hip_max_rad - hip;
    g[r++] = knee - lim.knee_min_rad;
    g[r++] = lim.knee_max_rad - knee;
  }
}

EnergyBreakdown CalcEnergy(const PlantModel& model, const HybridState& hybrid,
                           const StateVector& y, PlantEvaluation& eval) {
  PlantInput no_input;
  CalcForces(model, hybrid, no_input, y, eval);
  CalcKinematics(model, y, eval.kinematics);  // all point velocities
  const Kinematics& kin = eval.kinematics;
  const PlantParameters& p = model.parameters;
  EnergyBreakdown e;
  for (int j = 0; j < kNumJoints; ++j) {
    const BodyInertia& b = model.body[j];
    if (b.mass_kg == 0.0) continue;
    const SpatialInertia I = SpatialInertia::Of(b, kin.R_B_body[j], kin.p_B_body[j]);
    e.kinetic_j += 0.5 * kin.velocity_B[j].dot(I * kin.velocity_B[j]);
    const Vector3d c_W =
        model.pivot_W_m + kin.R_WB * (kin.p_B_body[j] + kin.R_B_body[j] * b.com_m);
    e.gravity_j += b.mass_kg * p.gravity_m_s2 * c_W.z();
  }
  for (int a = 0; a < kNumActuators; ++a) {
    const double w = y[state_index::kMotorRate + a];
    e.kinetic_j += 0.5 * p.motor.inertia_kg_m2 * w * w;
    e.elastic_j += eval.usea[a].potential_energy_j;
  }
  const auto& lim = p.joint_limits;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    e.elastic_j += CalcJointLimitTorque(y[h], 0, lim.hip_min_rad, lim.hip_max_rad,
                                        lim.stiffness_nm_rad, 0)
                       .potential_energy_j;
    e.elastic_j += CalcJointLimitTorque(y[k], 0, lim.knee_min_rad, lim.knee_max_rad,
                                        lim.stiffness_nm_rad, 0)
                       .potential_energy_j;
  }
  for (int c = 0; c < model.num_contact_points; ++c) {
    e.elastic_j += eval.contact[c].potential_energy_j;
  }
  (void)hybrid;
  return e;
}

double TorsoHeight(const PlantModel& model, double boom_elevation_rad) {
  return model.parameters.boom.pivot_height_m +
         model.torso_centre_radius_m * std::sin(boom_elevation_rad);
}

double TorsoHorizontalVelocity(const PlantModel& model, double boom_elevation_rad,
                               double boom_yaw_rate_rad_s) {
  return model.torso_centre_radius_m * std::cos(boom_elevation_rad) * boom_yaw_rate_rad_s;
}

}  // namespace kurmet::plant
