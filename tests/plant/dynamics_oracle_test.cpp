// The specialised dynamics (plant_dynamics.cpp: the tree's zeros and the legs' planarity
// written out) against a small, general oracle: the textbook composite-rigid-body and
// recursive Newton-Euler algorithms (Featherstone, RBDA ch. 2) over the parent array, with
// 6-D spatial vectors about the world origin, every body placed by full rotations. Frame,
// reference point and algebra all differ from the fast path, so agreement to round-off
// pins the physics of M, h, the contact force assembly and the accelerations.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "plant/plant_dynamics.hpp"
#include "plant/rotations.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

// Entries of M reach 70 kg m^2 and of h a few hundred N m; both are sums of a few dozen
// products, so the two algorithms agree to a small multiple of 1e-16 relative.
constexpr double kRelTol = 1e-12;

/// Poses, joint axes and velocities of every body in world, about the world origin.
struct OracleTree {
  std::array<Eigen::Matrix3d, kNumJoints> R_W;  // body orientation
  std::array<Eigen::Vector3d, kNumJoints> o_W;  // body frame origin
  std::array<Vector6d, kNumJoints> axis;
  std::array<Vector6d, kNumJoints> velocity;
};

Vector6d Axis(const Eigen::Vector3d& direction, const Eigen::Vector3d& point) {
  Vector6d s;
  s << direction, point.cross(direction);
  return s;
}

OracleTree BuildTree(const PlantModel& m, const StateVector& y) {
  OracleTree t;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX();
  t.R_W[kBoomYaw] = RotZ(y[kBoomYaw]);
  t.o_W[kBoomYaw] = m.pivot_W_m;
  t.axis[kBoomYaw] = Axis(Eigen::Vector3d::UnitZ(), m.pivot_W_m);
  const Eigen::Matrix3d R_WB = RotZ(y[kBoomYaw]) * RotY(-y[kBoomElevation]);
  t.R_W[kBoomElevation] = R_WB;
  t.o_W[kBoomElevation] = m.pivot_W_m;
  t.axis[kBoomElevation] = Axis(-(R_WB * Eigen::Vector3d::UnitY()), m.pivot_W_m);
  const std::array<int, kNumLegs> hips = {kRightHip, kLeftHip};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int h = hips[leg], k = h + 1;
    t.R_W[h] = R_WB * m.R_B_zscrew * RotZ(y[h]);
    t.o_W[h] = m.pivot_W_m + R_WB * (m.hip_x_B_m[leg] * X);
    t.R_W[k] = t.R_W[h] * RotZ(y[k]);
    t.o_W[k] = t.o_W[h] + t.R_W[h] * (m.parameters.legs.thigh_length_m * X);
    // Every leg joint turns about its link's z axis.
    t.axis[h] = Axis(t.R_W[h].col(2), t.o_W[h]);
    t.axis[k] = Axis(t.R_W[k].col(2), t.o_W[k]);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const int p = m.parent[j];
    t.velocity[j] =
        (p < 0 ? Vector6d::Zero() : t.velocity[p]) + t.axis[j] * y[state_index::kJointRate + j];
  }
  return t;
}

std::array<SpatialInertia, kNumJoints> Inertias(const PlantModel& m, const OracleTree& t) {
  std::array<SpatialInertia, kNumJoints> I;
  for (int j = 0; j < kNumJoints; ++j) I[j] = SpatialInertia::Of(m.body[j], t.R_W[j], t.o_W[j]);
  return I;
}

bool IsAncestorOrSelf(const PlantModel& m, int i, int j) {
  for (int b = j; b >= 0; b = m.parent[b])
    if (b == i) return true;
  return false;
}

Matrix6d OracleMassMatrix(const PlantModel& m, const OracleTree& t) {
  std::array<SpatialInertia, kNumJoints> composite = Inertias(m, t);
  for (int j = kNumJoints - 1; j > 0; --j) composite[m.parent[j]] += composite[j];
  Matrix6d M = Matrix6d::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    const Vector6d F = composite[j] * t.axis[j];
    for (int i = 0; i < kNumJoints; ++i) {
      if (IsAncestorOrSelf(m, i, j)) M(i, j) = M(j, i) = t.axis[i].dot(F);
    }
  }
  return M;
}

/// RNEA with q'' = 0; external_W are spatial forces on each body about the world origin.
Vector6d OracleBias(const PlantModel& m, const OracleTree& t, const StateVector& y,
                    const std::array<Vector6d, kNumJoints>& external_W) {
  const std::array<SpatialInertia, kNumJoints> I = Inertias(m, t);
  std::array<Vector6d, kNumJoints> acc, f;
  Vector6d base;
  base << 0, 0, 0, 0, 0, m.parameters.gravity_m_s2;  // gravity as an upward base acceleration
  for (int j = 0; j < kNumJoints; ++j) {
    const int p = m.parent[j];
    acc[j] = (p < 0 ? base : acc[p]) +
             CrossMotion(t.velocity[j], t.axis[j] * y[state_index::kJointRate + j]);
    f[j] = I[j] * acc[j] + CrossForce(t.velocity[j], I[j] * t.velocity[j]) - external_W[j];
  }
  Vector6d h;
  for (int j = kNumJoints - 1; j >= 0; --j) {
    h[j] = t.axis[j].dot(f[j]);
    if (m.parent[j] >= 0) f[m.parent[j]] += f[j];
  }
  return h;
}

StateVector RandomState(const PlantModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> yaw(-3.0, 3.0), elev(-0.2, 0.2), hip(-1.2, 1.2),
      knee(0.0, 2.1), rate(-8.0, 8.0), motor(-150.0, 150.0);
  StateVector y =
      test::RestState(m, yaw(rng), elev(rng), {hip(rng), knee(rng), hip(rng), knee(rng)});
  for (int j = 0; j < kNumJoints; ++j) JointRate(y, j) = rate(rng);
  for (int a = 0; a < kNumActuators; ++a) MotorAngle(y, a) += motor(rng);
  return y;
}

/// Every point in a random mode: air, stick (anchor near the point) or slip (random direction).
HybridState RandomModes(const PlantModel& m, const StateVector& y, std::mt19937& rng) {
  Kinematics kin;
  CalcKinematics(m, y, kin);
  std::uniform_int_distribution<int> mode(0, 2);
  std::uniform_real_distribution<double> offset(-0.02, 0.02), angle(-3.2, 3.2);
  HybridState hybrid = InitialHybridState(m);
  for (int c = 0; c < m.num_contact_points; ++c) {
    ContactPointState& s = hybrid.contact[c];
    s.mode = static_cast<ContactMode>(mode(rng));
    s.anchor_m = kin.p_W_point[c].head<2>() + Eigen::Vector2d(offset(rng), offset(rng));
    const double a = angle(rng);
    s.slip_direction = Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return hybrid;
}

double MaxAbs(const Matrix6d& a) {
  return std::max(1.0, a.cwiseAbs().maxCoeff());
}

TEST(DynamicsOracle, MassMatrixMatchesGeneralCrba) {
  const auto model = test::LoadModel();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const StateVector y = RandomState(*model, rng);
    Kinematics kin;
    CalcKinematics(*model, y, kin);
    std::array<SpatialInertia, kNumJoints> inertia;
    CalcBodyInertias(*model, kin, inertia);
    Matrix6d M;
    CalcMassMatrix(*model, kin, inertia, M);
    const Matrix6d M_ref = OracleMassMatrix(*model, BuildTree(*model, y));
    EXPECT_LT((M - M_ref).cwiseAbs().maxCoeff(), kRelTol * MaxAbs(M_ref)) << "trial " << trial;
  }
}

TEST(DynamicsOracle, KinematicsOfFootPointsMatchesFullRotations) {
  const auto model = test::LoadModel();
  std::mt19937 rng(11);
  const int per_foot = model->parameters.foot.contact_points;
  for (int trial = 0; trial < 100; ++trial) {
    const StateVector y = RandomState(*model, rng);
    Kinematics kin;
    CalcKinematics(*model, y, kin);
    const OracleTree t = BuildTree(*model, y);
    for (int c = 0; c < model->num_contact_points; ++c) {
      const int k = c < per_foot ? kRightKnee : kLeftKnee;
      const Eigen::Vector3d p = t.o_W[k] + t.R_W[k] * model->foot_points_shank_m[c % per_foot];
      const Eigen::Vector3d v = t.velocity[k].tail<3>() + t.velocity[k].head<3>().cross(p);
      EXPECT_LT((kin.p_W_point[c] - p).norm(), 1e-14) << trial << " point " << c;
      EXPECT_LT((kin.v_W_point[c] - v).norm(), kRelTol * std::max(1.0, v.norm())) << c;
    }
  }
}

TEST(DynamicsOracle, BiasForcesWithExternalForcesOnEveryBodyMatchGeneralRnea) {
  const auto model = test::LoadModel();
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> load(-50.0, 50.0);
  for (int trial = 0; trial < 200; ++trial) {
    const StateVector y = RandomState(*model, rng);
    Kinematics kin;
    CalcKinematics(*model, y, kin);
    std::array<SpatialInertia, kNumJoints> inertia;
    CalcBodyInertias(*model, kin, inertia);
    // The same forces in B about the pivot (fast path) and in W about the origin (oracle).
    std::array<Vector6d, kNumJoints> external_B, external_W;
    for (int j = 0; j < kNumJoints; ++j) {
      for (int i = 0; i < 6; ++i) external_B[j][i] = load(rng);
      const Eigen::Vector3d f_W = kin.R_WB * external_B[j].tail<3>();
      external_W[j] << kin.R_WB * external_B[j].head<3>() + model->pivot_W_m.cross(f_W), f_W;
    }
    const Vector6d h = CalcBiasForces(*model, kin, inertia, y, external_B);
    const Vector6d h_ref = OracleBias(*model, BuildTree(*model, y), y, external_W);
    const double scale = std::max(1.0, h_ref.cwiseAbs().maxCoeff());
    EXPECT_LT((h - h_ref).cwiseAbs().maxCoeff(), kRelTol * scale) << "trial " << trial;
  }
}

TEST(DynamicsOracle, AccelerationsWithContactMatchGeneralDynamics) {
  const auto model = test::LoadModel();
  std::mt19937 rng(17);
  std::bernoulli_distribution lock(0.15);
  const int per_foot = model->parameters.foot.contact_points;
  for (int trial = 0; trial < 200; ++trial) {
    const StateVector y = RandomState(*model, rng);
    HybridState hybrid = RandomModes(*model, y, rng);
    for (int j = 0; j < kNumJoints; ++j) hybrid.joint_locked[j] = lock(rng);
    PlantInput input;
    PlantEvaluation eval;
    EvaluatePlant(*model, hybrid, input, y, eval);

    // Oracle: the contact forces as spatial forces about the world origin on the shanks.
    const OracleTree t = BuildTree(*model, y);
    std::array<Vector6d, kNumJoints> external_W;
    for (auto& e : external_W) e.setZero();
    for (int c = 0; c < model->num_contact_points; ++c) {
      if (hybrid.contact[c].mode == ContactMode::kAir) continue;
      const int k = c < per_foot ? kRightKnee : kLeftKnee;
      const Eigen::Vector3d p = t.o_W[k] + t.R_W[k] * model->foot_points_shank_m[c % per_foot];
      const Eigen::Vector3d& F = eval.contact[c].force_W_n;
      external_W[k].head<3>() += p.cross(F);
      external_W[k].tail<3>() += F;
    }
    Matrix6d M = OracleMassMatrix(*model, t);
    Vector6d rhs = eval.generalized_force - OracleBias(*model, t, y, external_W);
    for (int j = 0; j < kNumJoints; ++j) {
      if (!hybrid.joint_locked[j]) continue;
      M.row(j).setZero();
      M.col(j).setZero();
      M(j, j) = 1.0;
      rhs[j] = 0.0;
    }
    const Vector6d qdd_ref = M.ldlt().solve(rhs);
    // q'' = M^-1 b: compare the residual in force units, where round-off is relative to b.
    const double scale = std::max(1.0, rhs.cwiseAbs().maxCoeff());
    EXPECT_LT((M * eval.joint_acceleration - rhs).cwiseAbs().maxCoeff(), kRelTol * scale)
        << "trial " << trial;
    EXPECT_LT((eval.joint_acceleration - qdd_ref).norm(), 1e-9 * std::max(1.0, qdd_ref.norm()))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace kurmet::plant
