#include "plant/plant_dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "plant/dc_motor.hpp"
#include "plant/gearbox.hpp"
#include "plant/joint_limits.hpp"

namespace kurmet::plant {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// R * Rz(angle) without forming Rz, given c = cos(angle) and sn = sin(angle): only the
/// first two columns mix.
Matrix3d PostRotZ(const Matrix3d& R, double c, double sn) {
  Matrix3d out;
  out.col(0) = c * R.col(0) + sn * R.col(1);
  out.col(1) = -sn * R.col(0) + c * R.col(1);
  out.col(2) = R.col(2);
  return out;
}

/// The moment part of the RNEA body force I a + v x* I v - f_ext of a body whose spatial
/// velocity v = [w; 0] and acceleration a = [alpha; g] have no linear part of their own
/// beyond the base's fictitious gravity g (the boom and the thighs about the pivot).
inline Vector3d MomentOfRotatingBody(const SpatialInertia& I, const Vector3d& w,
                                     const Vector3d& alpha, const Vector3d& g,
                                     const Vector3d& external_moment) {
  return I.rotational_kg_m2 * alpha + I.first_moment_kg_m.cross(g) +
         w.cross(I.rotational_kg_m2 * w) - external_moment;
}

constexpr std::array<int, kNumLegs> kHipJoint = {kRightHip, kLeftHip};
constexpr std::array<int, kNumLegs> kKneeJoint = {kRightKnee, kLeftKnee};
constexpr std::array<int, kNumLegs> kThighActuator = {kRightThigh, kLeftThigh};
constexpr std::array<int, kNumLegs> kShankActuator = {kRightShank, kLeftShank};

/// Scales one leg's two armature currents by LegSupplyScale, each kept inside its voltage
/// window. Rarely needed; out of line so that the motor terms' loop keeps its registers.
[[gnu::noinline]] void LimitLegSupply(const MotorConstants& motor, double rate_t, double rate_s,
                                      double& i_t, double& i_s) {
  const double scale = LegSupplyScale(motor, {i_t, i_s}, {rate_t, rate_s});
  if (scale < 1.0) {
    i_t = ArmatureCurrent(motor, scale * i_t, rate_t);
    i_s = ArmatureCurrent(motor, scale * i_s, rate_s);
  }
}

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

GroundedFootPoints FindGroundedFootPoints(const PlantModel& model, const HybridState& hybrid) {
  GroundedFootPoints g;
  const int per_foot = model.parameters.foot.contact_points;
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    g.leg_begin[leg] = n;
    for (int c = leg * per_foot; c < (leg + 1) * per_foot; ++c) {
      if (hybrid.contact[c].mode != ContactMode::kAir) g.index[n++] = c;
    }
  }
  g.leg_begin[kNumLegs] = n;
  return g;
}

void CalcKinematics(const PlantModel& model, const StateVector& y, Kinematics& kin,
                    const HybridState* hybrid, const GroundedFootPoints* only) {
  const auto qd = [&y](int j) { return y[state_index::kJointRate + j]; };
  // R_WB = Rz(yaw) * Ry(-elevation), multiplied out.
  double cy, sy, ce, se;
  kin.sincos[kBoomYaw].Evaluate(y[kBoomYaw], sy, cy);
  kin.sincos[kBoomElevation].Evaluate(y[kBoomElevation], se, ce);
  kin.R_WB << cy * ce, -sy, -cy * se, sy * ce, cy, -sy * se, se, 0, ce;
  const Matrix3d& R_WB = kin.R_WB;

  // Boom joints turn about axes through the pivot (the origin of B): yaw about world z,
  // elevation about -y of the yaw frame (= -y of B). Their axes, and so the boom's velocity,
  // have no linear part.
  const Vector3d yaw_axis = R_WB.row(2).transpose();
  kin.p_B_body[kBoomYaw].setZero();
  kin.p_B_body[kBoomElevation].setZero();
  kin.axis_B[kBoomYaw] << yaw_axis, 0, 0, 0;
  kin.axis_B[kBoomElevation] << 0, -1, 0, 0, 0, 0;
  const Vector3d w_yaw = yaw_axis * qd(kBoomYaw);
  const Vector3d w_boom(w_yaw.x(), w_yaw.y() - qd(kBoomElevation), w_yaw.z());
  kin.velocity_B[kBoomYaw] << w_yaw, 0, 0, 0;
  kin.velocity_B[kBoomElevation] << w_boom, 0, 0, 0;

  // Leg joints turn about B's x axis. The hips lie on it, so a hip axis [x; hip x x] and the
  // thigh's velocity have no linear part either; a knee axis has the linear part knee x x.
  const int per_foot = model.parameters.foot.contact_points;
  const Vector3d* foot_points = model.foot_points_shank_m.data();
  // The x and y axes in B of a leg link at absolute angle phi (c = cos phi, s = sin phi): the
  // first two columns of R_B_body = Rx(phi) * R_B_zscrew = R_B_zscrew * Rz(phi).
  const Vector3d zscrew_x = model.R_B_zscrew.col(0), zscrew_y = model.R_B_zscrew.col(1);
  const auto link_x_axis = [&](double c, double s) -> Vector3d {
    return c * zscrew_x + s * zscrew_y;
  };
  // The same axes in world: rotating by R_WB is linear, so R_WB zscrew_x and R_WB zscrew_y
  // once per evaluation serve every link (R_WB (c x + s y) = c R_WB x + s R_WB y).
  const Vector3d zscrew_x_W = R_WB * zscrew_x, zscrew_y_W = R_WB * zscrew_y;
  const Vector3d boom_axis_W = R_WB.col(0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    double ch, sh, ck, sk;
    kin.sincos[h].Evaluate(y[h], sh, ch);
    kin.sincos[k].Evaluate(y[k], sk, ck);
    // The shank's absolute angle is hip + knee: its rotation from the angle-sum identities.
    const double cs = ch * ck - sh * sk, ss = sh * ck + ch * sk;
    kin.cos_link_angle[h] = ch;
    kin.sin_link_angle[h] = sh;
    kin.cos_link_angle[k] = cs;
    kin.sin_link_angle[k] = ss;
    const Vector3d hip(model.hip_x_B_m[leg], 0, 0);
    const Vector3d knee = hip + model.parameters.legs.thigh_length_m * link_x_axis(ch, sh);
    kin.p_B_body[h] = hip;
    kin.p_B_body[k] = knee;
    kin.axis_B[h] << 1, 0, 0, 0, 0, 0;
    kin.axis_B[k] << 1, 0, 0, 0, knee.z(), -knee.y();
    const Vector3d w_thigh(w_boom.x() + qd(h), w_boom.y(), w_boom.z());
    kin.velocity_B[h] << w_thigh, 0, 0, 0;
    const Vector3d w_shank(w_thigh.x() + qd(k), w_thigh.y(), w_thigh.z());
    kin.velocity_B[k] << w_shank, kin.axis_B[k].tail<3>() * qd(k);

    // Foot points, in world. They lie in the shank's x-y plane: only the first two columns
    // of the shank's world rotation are needed.
    if (only != nullptr && only->leg_begin[leg] == only->leg_begin[leg + 1]) continue;
    const Vector3d e_x_W = cs * zscrew_x_W + ss * zscrew_y_W;
    const Vector3d e_y_W = cs * zscrew_y_W - ss * zscrew_x_W;
    const Vector3d knee_from_pivot_W =
        model.hip_x_B_m[leg] * boom_axis_W +
        model.parameters.legs.thigh_length_m * (ch * zscrew_x_W + sh * zscrew_y_W);
    const Vector3d knee_W = model.pivot_W_m + knee_from_pivot_W;
    const Vector3d w_W = R_WB * w_shank;
    // R_WB (u qd + w x knee) with u = knee x x, by R (a x b) = (R a) x (R b).
    const Vector3d v_knee_W =
        qd(k) * knee_from_pivot_W.cross(boom_axis_W) + w_W.cross(knee_from_pivot_W);
    const auto move_point = [&](int c, bool with_velocity) {
      const Vector3d& b = foot_points[c - leg * per_foot];
      const Vector3d r = b.x() * e_x_W + b.y() * e_y_W;  // from the knee
      kin.p_W_point[c] = knee_W + r;
      if (with_velocity) kin.v_W_point[c] = v_knee_W + w_W.cross(r);
    };
    if (only != nullptr) {
      for (int n = only->leg_begin[leg]; n < only->leg_begin[leg + 1]; ++n) {
        move_point(only->index[n], true);
      }
      continue;
    }
    for (int c = leg * per_foot; c < (leg + 1) * per_foot; ++c) {
      move_point(c, hybrid == nullptr || hybrid->contact[c].mode != ContactMode::kAir);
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
                const StateVector& y, PlantEvaluation& eval, const GroundedFootPoints* only) {
  const PlantParameters& p = model.parameters;
  CalcKinematics(model, y, eval.kinematics, &hybrid, only);
  LinkAngles(y, eval.link_angle_rad, eval.link_rate_rad_s);

  // Actuators: USEA torque on each link, motor current and gearbox reaction.
  for (int a = 0; a < kNumActuators; ++a) {
    const double motor_angle = y[state_index::kMotorAngle + a];
    const double motor_rate = y[state_index::kMotorRate + a];
    eval.usea[a] = CalcUseaTorques(model.usea, kUseaDirection[a], eval.link_angle_rad[a],
                                   eval.link_rate_rad_s[a], motor_angle, motor_rate);
    eval.gearbox_torque_nm[a] =
        GearboxInputTorque(model.gearbox, eval.usea[a].link_torque_nm, motor_rate);
  }
  CalcMotorTerms(model, input, y, eval);

  // Generalised forces. Parallel actuation (Eq. 2.1-2.2): both actuators act relative to
  // the torso, so the hip coordinate feels thigh + shank torque, the knee the shank torque.
  Vector6d& Q = eval.generalized_force;
  Q.setZero();
  Q[kBoomYaw] = -p.boom.yaw_damping_nm_s_rad * y[state_index::kJointRate + kBoomYaw];
  Q[kBoomElevation] = -p.boom.pitch_damping_nm_s_rad * y[state_index::kJointRate + kBoomElevation];
  const auto& lim = p.joint_limits;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    const double tau_t = eval.usea[kThighActuator[leg]].link_torque_nm;
    const double tau_s = eval.usea[kShankActuator[leg]].link_torque_nm;
    const auto hip_limit =
        CalcJointLimitTorque(y[h], y[state_index::kJointRate + h], lim.hip_min_rad, lim.hip_max_rad,
                             lim.stiffness_nm_rad, lim.damping_nm_s_rad2);
    const auto knee_limit =
        CalcJointLimitTorque(y[k], y[state_index::kJointRate + k], lim.knee_min_rad,
                             lim.knee_max_rad, lim.stiffness_nm_rad, lim.damping_nm_s_rad2);
    eval.joint_limit_torque_nm[h] = hip_limit.torque_nm;
    eval.joint_limit_torque_nm[k] = knee_limit.torque_nm;
    Q[h] += tau_t + tau_s + hip_limit.torque_nm;
    Q[k] += tau_s + knee_limit.torque_nm;
  }

  CalcContactForces(model, hybrid, eval, only);
}

void CalcContactForces(const PlantModel& model, const HybridState& hybrid, PlantEvaluation& eval,
                       const GroundedFootPoints* only) {
  const PlantParameters& p = model.parameters;
  const int per_foot = p.foot.contact_points;
  const Kinematics& kin = eval.kinematics;
  std::array<int, kMaxContactPoints> grounded_here;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    // The grounded points of this leg, from `only` or found here (zeroing the others), so
    // that one call site of the contact force remains (and is inlined).
    const int* points = grounded_here.data();
    int count = 0;
    if (only != nullptr) {
      points = only->index.data() + only->leg_begin[leg];
      count = only->leg_begin[leg + 1] - only->leg_begin[leg];
    } else {
      for (int c = leg * per_foot; c < (leg + 1) * per_foot; ++c) {
        if (hybrid.contact[c].mode != ContactMode::kAir) {
          grounded_here[count++] = c;
          continue;
        }
        ContactForce& f = eval.contact[c];
        f.force_W_n.setZero();
        f.normal_n = 0;
        f.potential_energy_j = 0;
      }
    }
    // The resultant is summed in locals: eval's own fields could alias the point forces.
    Vector3d force = Vector3d::Zero(), moment = Vector3d::Zero();
    for (int n = 0; n < count; ++n) {
      const int c = points[n];
      ContactForce& f = eval.contact[c];
      CalcContactForce(p.ground, hybrid.contact[c], kin.p_W_point[c], kin.v_W_point[c], f);
      force += f.force_W_n;
      moment += kin.p_W_point[c].cross(f.force_W_n);
    }
    eval.foot_force_W_n[leg] = force;
    eval.foot_moment_W_nm[leg] = moment;
  }
}

void CalcMotorTerms(const PlantModel& model, const PlantInput& input, const StateVector& y,
                    PlantEvaluation& eval) {
  const MotorConstants& motor = model.motor;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int t = kThighActuator[leg], s = kShankActuator[leg];
    const double rate_t = y[state_index::kMotorRate + t], rate_s = y[state_index::kMotorRate + s];
    double i_t = ArmatureCurrent(motor, input.commanded_current_a[t], rate_t);
    double i_s = ArmatureCurrent(motor, input.commanded_current_a[s], rate_s);
    // The leg's supply limit (dc_motor.hpp): both currents scaled by one factor, each kept
    // within what the supply voltage can drive. No terminal voltage exceeds the supply's, so
    // currents summing to at most limit / V in magnitude cannot reach the limit.
    if (std::abs(i_t) + std::abs(i_s) > motor.leg_supply_current_bound_a) {
      LimitLegSupply(motor, rate_t, rate_s, i_t, i_s);
    }
    eval.armature_current_a[t] = i_t;
    eval.armature_current_a[s] = i_s;
    eval.motor_acceleration_rad_s2[t] =
        MotorAcceleration(motor, i_t, rate_t, eval.gearbox_torque_nm[t]);
    eval.motor_acceleration_rad_s2[s] =
        MotorAcceleration(motor, i_s, rate_s, eval.gearbox_torque_nm[s]);
  }
}

double LegSupplyPower(const PlantModel& model, const StateVector& y, const PlantEvaluation& eval,
                      int leg) {
  const int thigh = kThighActuator[leg], shank = kShankActuator[leg];
  return LegSupplyPower(model.motor,
                        {eval.armature_current_a[thigh], eval.armature_current_a[shank]},
                        {y[state_index::kMotorRate + thigh], y[state_index::kMotorRate + shank]});
}

void CalcBodyInertias(const PlantModel& model, const Kinematics& kin,
                      std::array<SpatialInertia, kNumJoints>& inertia_B) {
  inertia_B[kBoomYaw] = SpatialInertia{};  // Boom1 is massless
  inertia_B[kBoomElevation] = model.boom_inertia_B;
  for (int j = kRightHip; j < kNumJoints; ++j) {
    // SpatialInertia::Of specialised to a rotation about B's x axis: the inertia about the
    // centre of mass is the zero-angle one turned by Rx, in closed form.
    const double c = kin.cos_link_angle[j], s = kin.sin_link_angle[j];
    const double m = model.body[j].mass_kg;
    const Matrix3d& J = model.leg_inertia_about_com_B0[j];
    const Vector3d& c0 = model.leg_com_B0[j];
    const Vector3d com =
        kin.p_B_body[j] + Vector3d(c0.x(), c * c0.y() - s * c0.z(), s * c0.y() + c * c0.z());
    const double cc = c * c, sc = s * c, ss = s * s;
    Matrix3d I;
    I(0, 0) = J(0, 0);
    I(0, 1) = c * J(0, 1) - s * J(0, 2);
    I(0, 2) = s * J(0, 1) + c * J(0, 2);
    I(1, 1) = cc * J(1, 1) - 2.0 * sc * J(1, 2) + ss * J(2, 2);
    I(2, 2) = ss * J(1, 1) + 2.0 * sc * J(1, 2) + cc * J(2, 2);
    I(1, 2) = sc * (J(1, 1) - J(2, 2)) + (cc - ss) * J(1, 2);
    // Parallel axes to the pivot: m (|c|^2 1 - c c^T).
    const double c2 = com.squaredNorm();
    I(0, 0) += m * (c2 - com.x() * com.x());
    I(1, 1) += m * (c2 - com.y() * com.y());
    I(2, 2) += m * (c2 - com.z() * com.z());
    I(0, 1) -= m * com.x() * com.y();
    I(0, 2) -= m * com.x() * com.z();
    I(1, 2) -= m * com.y() * com.z();
    I(1, 0) = I(0, 1);
    I(2, 0) = I(0, 2);
    I(2, 1) = I(1, 2);
    SpatialInertia& out = inertia_B[j];
    out.mass_kg = m;
    out.first_moment_kg_m = m * com;
    out.rotational_kg_m2 = I;
  }
}

void CalcMassMatrix(const PlantModel& model, const Kinematics& kin,
                    const std::array<SpatialInertia, kNumJoints>& inertia_B, Matrix6d& M) {
  // Composite-rigid-body algorithm written out for this tree, M_ij = s_i . (I^C_j s_j). The
  // boom axes [a; 0] and the hip axes [x; 0] have no linear part, so only the moment of a
  // composite's force I^C s is needed for them, and for an axis [x; 0] that moment is the
  // first column of the composite's rotational inertia. Each leg is a chain of two; the legs
  // couple only through the boom (zero entries between them). The yaw body is massless.
  (void)model;
  const Vector3d yaw_axis = kin.axis_B[kBoomYaw].head<3>();
  Matrix3d root = inertia_B[kBoomElevation].rotational_kg_m2;
  M.block<2, 2>(kRightHip, kLeftHip).setZero();
  M.block<2, 2>(kLeftHip, kRightHip).setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    const SpatialInertia& thigh = inertia_B[h];
    const SpatialInertia& shank = inertia_B[k];
    root += thigh.rotational_kg_m2;
    root += shank.rotational_kg_m2;
    // The shank's force for the knee axis [x; u]: I [x; u] = [I_O x + h x u; m u - h x x].
    const Vector3d u = kin.axis_B[k].tail<3>();
    const Vector3d& first_moment = shank.first_moment_kg_m;
    const Vector3d n_knee = shank.rotational_kg_m2.col(0) + first_moment.cross(u);
    const Vector3d f_knee =
        shank.mass_kg * u - Vector3d(0, first_moment.z(), -first_moment.y());  // h x x
    const Vector3d n_hip = thigh.rotational_kg_m2.col(0) + shank.rotational_kg_m2.col(0);
    M(k, k) = n_knee.x() + u.dot(f_knee);
    M(k, h) = M(h, k) = n_knee.x();
    M(k, kBoomElevation) = M(kBoomElevation, k) = -n_knee.y();  // elevation axis -y
    M(k, kBoomYaw) = M(kBoomYaw, k) = yaw_axis.dot(n_knee);
    M(h, h) = n_hip.x();
    M(h, kBoomElevation) = M(kBoomElevation, h) = -n_hip.y();
    M(h, kBoomYaw) = M(kBoomYaw, h) = yaw_axis.dot(n_hip);
  }
  M(kBoomElevation, kBoomElevation) = root(1, 1);
  M(kBoomYaw, kBoomElevation) = M(kBoomElevation, kBoomYaw) = -yaw_axis.dot(root.col(1));
  M(kBoomYaw, kBoomYaw) = yaw_axis.dot(root * yaw_axis);
}

Vector6d CalcBiasForces(const PlantModel& model, const Kinematics& kin,
                        const std::array<SpatialInertia, kNumJoints>& inertia_B,
                        const StateVector& y,
                        const std::array<Vector6d, kNumJoints>& external_force_B) {
  // Recursive Newton-Euler with q'' = 0, written out for this tree; gravity as a fictitious
  // upward acceleration g_B of the base (world +z, expressed in B). The boom and the thighs
  // have no linear velocity about the pivot, so their accelerations are [alpha; g_B] and only
  // the moments of their forces reach a joint (their joint axes have no linear part). The
  // massless yaw body carries no force of its own, and its acceleration is the base's (the
  // yaw joint's own velocity product vanishes).
  const auto qd = [&y](int j) { return y[state_index::kJointRate + j]; };
  const Vector3d g_B = model.parameters.gravity_m_s2 * kin.R_WB.row(2).transpose();
  const auto moment_of_rotating_body = [&](int j, const Vector3d& alpha) {
    return MomentOfRotatingBody(inertia_B[j], kin.velocity_B[j].head<3>(), alpha, g_B,
                                external_force_B[j].head<3>());
  };
  // alpha = w x (a qd) for an axis a = -y (elevation) or x (hip), written out.
  const Vector3d w_boom = kin.velocity_B[kBoomElevation].head<3>();
  const double qd_elevation = qd(kBoomElevation);
  const Vector3d alpha_boom(qd_elevation * w_boom.z(), 0, -qd_elevation * w_boom.x());
  Vector3d n_boom = moment_of_rotating_body(kBoomElevation, alpha_boom);
  Vector6d h;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int hip = kHipJoint[leg], knee = kKneeJoint[leg];
    const Vector3d w_thigh = kin.velocity_B[hip].head<3>();
    const Vector3d alpha_thigh = alpha_boom + qd(hip) * Vector3d(0, w_thigh.z(), -w_thigh.y());
    // The shank moves with a linear velocity about the pivot: the general spatial form.
    // acc_thigh + v x (s qd) with the knee axis s = [x; u], u = (0, u_y, u_z), and the
    // shank's velocity v = [w; u qd]: the cross product written out on those zeros,
    // v x (s qd) = qd [w x x; w x u + qd (u x x)].
    const Vector3d w = kin.velocity_B[knee].head<3>();
    const Vector3d u = kin.axis_B[knee].tail<3>();
    const double qd_knee = qd(knee);
    Vector6d acc_shank;
    acc_shank << alpha_thigh.x(), alpha_thigh.y() + qd_knee * w.z(),
        alpha_thigh.z() - qd_knee * w.y(), g_B.x() + qd_knee * (w.y() * u.z() - w.z() * u.y()),
        g_B.y() + qd_knee * (-w.x() * u.z() + qd_knee * u.z()),
        g_B.z() + qd_knee * (w.x() * u.y() - qd_knee * u.y());
    const SpatialInertia& I = inertia_B[knee];
    const Vector6d& v = kin.velocity_B[knee];
    const Vector6d f_shank = I * acc_shank + CrossForce(v, I * v) - external_force_B[knee];
    const Vector3d n_thigh = moment_of_rotating_body(hip, alpha_thigh) + f_shank.head<3>();
    h[knee] = kin.axis_B[knee].dot(f_shank);
    h[hip] = n_thigh.x();  // hip axis [x; 0]
    n_boom += n_thigh;
  }
  h[kBoomElevation] = -n_boom.y();  // elevation axis [-y; 0]
  // A force on the massless yaw body loads the yaw joint only.
  n_boom -= external_force_B[kBoomYaw].head<3>();
  h[kBoomYaw] = kin.axis_B[kBoomYaw].head<3>().dot(n_boom);
  return h;
}

Vector6d CalcBiasForces(const PlantModel& model, const StateVector& y) {
  Kinematics kin;
  CalcKinematics(model, y, kin);
  std::array<SpatialInertia, kNumJoints> inertia;
  CalcBodyInertias(model, kin, inertia);
  std::array<Vector6d, kNumJoints> no_external;
  for (auto& f : no_external) f.setZero();
  return CalcBiasForces(model, kin, inertia, y, no_external);
}

void EvaluatePlant(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                   const StateVector& y, PlantEvaluation& eval) {
  CalcForces(model, hybrid, input, y, eval);
  CalcAccelerations(model, hybrid, y, eval);
}

void CalcAccelerations(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                       PlantEvaluation& eval) {
  const Kinematics& kin = eval.kinematics;

  // Contact forces act on the shanks: each foot's resultant as a spatial force [n; F] about
  // the pivot, in B (n = moment about W's origin - pivot x F, zero for a foot in the air).
  std::array<Vector6d, kNumJoints> external;
  for (auto& e : external) e.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vector3d& F_W = eval.foot_force_W_n[leg];
    const Vector3d moment_W = eval.foot_moment_W_nm[leg] - model.pivot_W_m.cross(F_W);
    Vector6d& e = external[kKneeJoint[leg]];
    e.head<3>() = kin.R_WB.transpose() * moment_W;
    e.tail<3>() = kin.R_WB.transpose() * F_W;
  }

  std::array<SpatialInertia, kNumJoints> inertia_B;
  CalcBodyInertias(model, kin, inertia_B);
  Matrix6d M;
  CalcMassMatrix(model, kin, inertia_B, M);
  Vector6d rhs = eval.generalized_force - CalcBiasForces(model, kin, inertia_B, y, external);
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

void RootsFromEvaluation(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                         const PlantEvaluation& eval, double* g) {
  const RootLayout roots(model.num_contact_points);
  for (int c = 0; c < model.num_contact_points; ++c) {
    g[roots.ContactHeight(c)] = eval.kinematics.p_W_point[c].z();
    // Selects rather than a switch: the modes along the feet follow no pattern a branch
    // predictor learns, and the guards are evaluated after every step.
    const ContactMode mode = hybrid.contact[c].mode;
    const double stick_or_slip = mode == ContactMode::kStick ? eval.contact[c].stick_margin_n
                                                             : eval.contact[c].slip_speed_m_s;
    g[roots.StickSlip(c)] = mode == ContactMode::kAir ? 1.0 : stick_or_slip;
  }
  for (int a = 0; a < kNumActuators; ++a) g[roots.Hardstop(a)] = eval.usea[a].hardstop_gap_rad;
  const auto& lim = model.parameters.joint_limits;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = kHipJoint[leg], k = kKneeJoint[leg];
    g[roots.LowerJointLimit(h)] = y[h] - lim.hip_min_rad;
    g[roots.UpperJointLimit(h)] = lim.hip_max_rad - y[h];
    g[roots.LowerJointLimit(k)] = y[k] - lim.knee_min_rad;
    g[roots.UpperJointLimit(k)] = lim.knee_max_rad - y[k];
  }
}

EnergyBreakdown CalcEnergy(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                           PlantEvaluation& eval) {
  CalcForces(model, hybrid, PlantInput{}, y, eval);
  return CalcEnergy(model, y, eval);
}

EnergyBreakdown CalcEnergy(const PlantModel& model, const StateVector& y,
                           const PlantEvaluation& eval) {
  const Kinematics& kin = eval.kinematics;
  const PlantParameters& p = model.parameters;
  EnergyBreakdown e;
  for (int j = 0; j < kNumJoints; ++j) {
    const BodyInertia& b = model.body[j];
    if (b.mass_kg == 0.0) continue;
    const Matrix3d R_B_body =
        j < kRightHip ? Matrix3d::Identity()
                      : PostRotZ(model.R_B_zscrew, kin.cos_link_angle[j], kin.sin_link_angle[j]);
    const SpatialInertia I = SpatialInertia::Of(b, R_B_body, kin.p_B_body[j]);
    e.kinetic_j += 0.5 * kin.velocity_B[j].dot(I * kin.velocity_B[j]);
    const Vector3d c_W = model.pivot_W_m + kin.R_WB * (kin.p_B_body[j] + R_B_body * b.com_m);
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
    e.elastic_j +=
        CalcJointLimitTorque(y[h], 0, lim.hip_min_rad, lim.hip_max_rad, lim.stiffness_nm_rad, 0)
            .potential_energy_j;
    e.elastic_j +=
        CalcJointLimitTorque(y[k], 0, lim.knee_min_rad, lim.knee_max_rad, lim.stiffness_nm_rad, 0)
            .potential_energy_j;
  }
  for (int c = 0; c < model.num_contact_points; ++c) {
    e.elastic_j += eval.contact[c].potential_energy_j;
  }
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
