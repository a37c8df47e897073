// The rigid-body tree: mass properties built from Tables A.1-A.3, the mass matrix against a
// hand computation and against the kinetic energy, and the bias forces against Lagrange's
// equations and the gravity potential.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "plant/plant_dynamics.hpp"
#include "plant_test_support.hpp"

namespace kurmet::plant {
namespace {

using test::HandBodiesLegsStraight;
using test::HandBody;
using test::HandLockedRobot;
using test::HandShift;
using test::LoadModel;
using test::RestState;

// Mass properties are sums of a handful of products of O(1..100) numbers; entries of M reach
// 70 kg m^2: relative round-off.
constexpr double kInertiaRelTol = 1e-12;
// Central differences of energies O(100 J) with step 1e-6: round-off 1e-16 * 100 / 1e-6 and
// truncation h^2 * O(100) are both < 1e-7.
constexpr double kFiniteDifferenceTol = 1e-6;

Matrix6d MassMatrix(const PlantModel& m, const StateVector& y) {
  Kinematics kin;
  CalcKinematics(m, y, kin);
  std::array<SpatialInertia, kNumJoints> inertia;
  CalcBodyInertias(m, kin, inertia);
  Matrix6d M;
  CalcMassMatrix(m, kin, inertia, M);
  return M;
}

Vector6d Bias(const PlantModel& m, const StateVector& y) {
  return CalcBiasForces(m, y);
}

EnergyBreakdown Energy(const PlantModel& m, const StateVector& y) {
  PlantEvaluation eval;
  return CalcEnergy(m, InitialHybridState(m), y, eval);
}

/// A random state inside the joint limits with random joint rates and the motors still.
StateVector RandomState(const PlantModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> yaw(-3.0, 3.0), elev(-0.3, 0.6), hip(-1.2, 1.2),
      knee(0.0, 2.1), rate(-3.0, 3.0);
  StateVector y = RestState(m, yaw(rng), elev(rng), {hip(rng), knee(rng), hip(rng), knee(rng)});
  for (int j = 0; j < kNumJoints; ++j) JointRate(y, j) = rate(rng);
  return y;
}

TEST(RigidBody, BoomAndTorsoCombinedFromTablesA1ToA3) {
  const auto model = LoadModel();
  const auto hand = HandBodiesLegsStraight(model->parameters);
  // Boom2 + pinned torso as one body in B: mass, COM and inertia about the joint COM.
  const HandBody& boom = hand[0];
  const HandBody& torso = hand[1];
  const double m = boom.mass_kg + torso.mass_kg;
  const Eigen::Vector3d c = (boom.mass_kg * boom.com_B + torso.mass_kg * torso.com_B) / m;
  const Eigen::Matrix3d I = boom.inertia_about_com_B + HandShift(boom.mass_kg, boom.com_B - c) +
                            torso.inertia_about_com_B + HandShift(torso.mass_kg, torso.com_B - c);
  const BodyInertia& b = model->body[kBoomElevation];
  EXPECT_NEAR(b.mass_kg, 2.70 + 12.1, 1e-12);
  EXPECT_LT((b.com_m - c).norm(), 1e-12);
  EXPECT_LT((b.inertia_about_com_kg_m2 - I).norm(), kInertiaRelTol * I.norm());
  // The boom's COM sits 1 m out along the boom (Table A.2), the torso frame 2.08 m out.
  EXPECT_NEAR(boom.com_B.x(), 1.0, 1e-15);
  EXPECT_NEAR(torso.com_B.x(), 2.08 + 0.0849, 1e-15);
  EXPECT_NEAR(torso.com_B.z(), 0.138, 1e-15);
  EXPECT_EQ(model->body[kBoomYaw].mass_kg, 0.0);  // Boom1 is massless
}

TEST(RigidBody, LegLinksInTheirOwnFrames) {
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const auto about_com = [](double m, const Vec3Param& c,
                            const InertiaParam& i) -> Eigen::Matrix3d {
    return test::HandTensor(i) - HandShift(m, Eigen::Vector3d(c[0], c[1], c[2]));
  };
  const Eigen::Matrix3d thigh_r =
      about_com(p.legs.thigh_mass_kg, p.legs.right_thigh_com_m, p.legs.thigh_inertia_kg_m2);
  const Eigen::Matrix3d thigh_l =
      about_com(p.legs.thigh_mass_kg, p.legs.left_thigh_com_m, p.legs.thigh_inertia_kg_m2);
  const Eigen::Matrix3d shank =
      about_com(p.legs.shank.mass_kg, p.legs.shank.com_m, p.legs.shank.inertia_kg_m2);
  EXPECT_LT((model->body[kRightHip].inertia_about_com_kg_m2 - thigh_r).norm(), 1e-15);
  EXPECT_LT((model->body[kLeftHip].inertia_about_com_kg_m2 - thigh_l).norm(), 1e-15);
  EXPECT_LT((model->body[kRightKnee].inertia_about_com_kg_m2 - shank).norm(), 1e-15);
  EXPECT_LT((model->body[kLeftKnee].inertia_about_com_kg_m2 - shank).norm(), 1e-15);
  EXPECT_NEAR(model->body[kRightHip].com_m.x(), 0.0784, 1e-15);
  EXPECT_NEAR(model->body[kLeftHip].com_m.z(), 0.0015, 1e-15);
  // Total biped mass, Table A.1: 14.98 kg.
  EXPECT_NEAR(p.torso.link.mass_kg + 2 * (p.legs.thigh_mass_kg + p.legs.shank.mass_kg), 14.98,
              1e-12);
}

TEST(RigidBody, GeometryOfHipsAndTorsoCentre) {
  const auto model = LoadModel();
  // NOTES.md: torso frame 2.08 m out, hips at 2.08 m and 2.26 m, torso centre 2.17 m.
  EXPECT_NEAR(model->hip_x_B_m[kRightLeg], 2.08, 1e-15);
  EXPECT_NEAR(model->hip_x_B_m[kLeftLeg], 2.26, 1e-15);
  EXPECT_NEAR(model->torso_centre_radius_m, 2.17, 1e-15);
  // Legs straight under the hips with the boom level: the foot tips touch the ground.
  Kinematics kin;
  CalcKinematics(*model, RestState(*model, 0.4, 0.0), kin);
  const int per_foot = model->parameters.foot.contact_points;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    double lowest = 1e9;
    for (int i = 0; i < per_foot; ++i)
      lowest = std::min(lowest, kin.p_W_point[leg * per_foot + i].z());
    EXPECT_NEAR(lowest, 0.0, 1e-12) << leg;
    // Hip on the boom axis at its radius (B frame, from the pivot).
    EXPECT_LT(
        (kin.p_B_body[kRightHip + 2 * leg] - Eigen::Vector3d(model->hip_x_B_m[leg], 0, 0)).norm(),
        1e-12);
  }
  // A positive hip angle swings the foot forward (+y of B, +y of the world at yaw 0).
  Kinematics swing;
  CalcKinematics(*model, RestState(*model, 0.0, 0.0, {0.3, 0.0, 0.0, 0.0}), swing);
  EXPECT_NEAR(swing.p_B_body[kRightKnee].y(), 0.25 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(swing.p_B_body[kRightKnee].z(), -0.25 * std::cos(0.3), 1e-12);
  double tip_y = -1e9;
  for (int i = 0; i < per_foot; ++i) tip_y = std::max(tip_y, swing.p_W_point[i].y());
  EXPECT_GT(tip_y, 0.4 * std::sin(0.3));
}

TEST(RigidBody, MassMatrixAtTheZeroPoseMatchesAHandComputation) {
  // M_ij = sum over bodies b moved by both joints of a_i' I_b a_j + m_b (a_i x r_ib).(a_j x r_jb),
  // with a the joint axis, r_ib = c_b - (a point on axis i), I_b about the COM.
  const auto model = LoadModel();
  const auto& p = model->parameters;
  const auto hand = HandBodiesLegsStraight(p);
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ(), O = Eigen::Vector3d::Zero();
  const double hip_r = model->hip_x_B_m[kRightLeg], hip_l = model->hip_x_B_m[kLeftLeg];
  const double Lt = p.legs.thigh_length_m;
  // Joint axes and points at q = 0 (B = W): yaw about +z, elevation about -y (raises the
  // boom end), leg joints about +x at the hips and knees.
  const std::array<Eigen::Vector3d, 6> axis = {Z, -Y, X, X, X, X};
  const std::array<Eigen::Vector3d, 6> point = {
      O, O, hip_r * X, hip_r * X - Lt * Z, hip_l * X, hip_l * X - Lt * Z};
  // Bodies moved by each joint (indices into hand[]).
  const std::array<std::vector<int>, 6> moved = {
      std::vector<int>{0, 1, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5}, {2, 3}, {3}, {4, 5}, {5}};
  Matrix6d expected = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      for (int b : moved[i]) {
        if (std::find(moved[j].begin(), moved[j].end(), b) == moved[j].end()) continue;
        const HandBody& body = hand[b];
        const Eigen::Vector3d vi = axis[i].cross(body.com_B - point[i]);
        const Eigen::Vector3d vj = axis[j].cross(body.com_B - point[j]);
        expected(i, j) +=
            axis[i].dot(body.inertia_about_com_B * axis[j]) + body.mass_kg * vi.dot(vj);
      }
    }
  }
  StateVector y = RestState(*model, 0.0, 0.0);
  const Matrix6d M = MassMatrix(*model, y);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(M(i, j), expected(i, j), kInertiaRelTol * expected.norm()) << i << "," << j;
    }
  }
  // And the locked robot's inertia about the pitch axis from the composite body.
  EXPECT_NEAR(M(kBoomElevation, kBoomElevation), HandLockedRobot(p).inertia_about_pivot_B(1, 1),
              kInertiaRelTol * 100);
}

TEST(RigidBody, MassMatrixSymmetricPositiveDefinite) {
  const auto model = LoadModel();
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Matrix6d M = MassMatrix(*model, RandomState(*model, rng));
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    EXPECT_EQ(Eigen::LLT<Matrix6d>(M).info(), Eigen::Success);
  }
}

TEST(RigidBody, KineticEnergyIsHalfQdotMQdot) {
  const auto model = LoadModel();
  std::mt19937 rng(2);
  for (int i = 0; i < 200; ++i) {
    const StateVector y = RandomState(*model, rng);
    const Vector6d qd = y.segment<6>(state_index::kJointRate);
    const double from_M = 0.5 * qd.dot(MassMatrix(*model, y) * qd);
    EXPECT_NEAR(Energy(*model, y).kinetic_j, from_M, kInertiaRelTol * std::max(1.0, from_M));
  }
}

TEST(RigidBody, MotorKineticEnergyIsHalfJmOmegaSquared) {
  const auto model = LoadModel();
  StateVector y = RestState(*model, 0.0, 0.2);
  const std::array<double, 4> w = {100.0, -250.0, 30.0, 1000.0};
  double expected = 0;
  for (int a = 0; a < 4; ++a) {
    MotorRate(y, a) = w[a];
    expected += 0.5 * model->parameters.motor.inertia_kg_m2 * w[a] * w[a];
  }
  EXPECT_NEAR(Energy(*model, y).kinetic_j, expected, 1e-12 * expected);
}

TEST(RigidBody, GravityPotentialOfTheZeroPose) {
  const auto model = LoadModel();
  const auto& p = model->parameters;
  double expected = 0;
  for (const auto& b : HandBodiesLegsStraight(p)) {
    expected += b.mass_kg * p.gravity_m_s2 * (p.boom.pivot_height_m + b.com_B.z());
  }
  EXPECT_NEAR(Energy(*model, RestState(*model, 1.0, 0.0)).gravity_j, expected, 1e-12 * expected);
}

TEST(RigidBody, GravityForceIsTheGradientOfThePotential) {
  const auto model = LoadModel();
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    StateVector y = RandomState(*model, rng);
    y.segment<6>(state_index::kJointRate).setZero();
    const Vector6d h = Bias(*model, y);  // = dV/dq at rest
    for (int j = 0; j < kNumJoints; ++j) {
      StateVector a = y, b = y;
      const double step = 1e-6;
      a[j] += step;
      b[j] -= step;
      const double dV = (Energy(*model, a).gravity_j - Energy(*model, b).gravity_j) / (2 * step);
      EXPECT_NEAR(h[j], dV, kFiniteDifferenceTol) << "joint " << j;
    }
  }
}

TEST(RigidBody, BiasForcesAreLagrangesEquations) {
  // h(q, qd) = dM/dt qd - dT/dq + dV/dq (Lagrange), with dM/dt = sum_k dM/dq_k qd_k; the
  // derivatives by central differences of the model's own M and CalcEnergy.
  const auto model = LoadModel();
  std::mt19937 rng(4);
  const double step = 1e-6;
  for (int i = 0; i < 30; ++i) {
    const StateVector y = RandomState(*model, rng);
    const Vector6d qd = y.segment<6>(state_index::kJointRate);
    Matrix6d Mdot = Matrix6d::Zero();
    Vector6d dT = Vector6d::Zero(), dV = Vector6d::Zero();
    for (int k = 0; k < kNumJoints; ++k) {
      StateVector a = y, b = y;
      a[k] += step;
      b[k] -= step;
      Mdot += (MassMatrix(*model, a) - MassMatrix(*model, b)) / (2 * step) * qd[k];
      const EnergyBreakdown ea = Energy(*model, a), eb = Energy(*model, b);
      dT[k] = (ea.kinetic_j - eb.kinetic_j) / (2 * step);
      dV[k] = (ea.gravity_j - eb.gravity_j) / (2 * step);
    }
    const Vector6d expected = Mdot * qd - dT + dV;
    const Vector6d h = Bias(*model, y);
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_NEAR(h[j], expected[j], 1e-5 * std::max(1.0, expected.norm())) << "joint " << j;
    }
  }
}

TEST(RigidBody, ContactForceEntersAsJacobianTranspose) {
  // M (a_with - a_without) = J' F for a force F at one foot point (J by central differences
  // of the model's contact point kinematics).
  const auto model = LoadModel();
  std::mt19937 rng(6);
  StateVector y = RandomState(*model, rng);
  HybridState air = InitialHybridState(*model);
  PlantEvaluation eval;
  CalcForces(*model, air, PlantInput{}, y, eval);
  const int c = 3;  // a right-foot point
  HybridState stuck = air;
  stuck.contact[c].mode = ContactMode::kStick;
  // The point is in the air, but a sticking point's anchor spring acts whatever its height:
  // an anchor 2 cm away gives a force of a few hundred newtons at a known point.
  stuck.contact[c].anchor_m = eval.kinematics.p_W_point[c].head<2>() + Eigen::Vector2d(0.01, -0.02);
  PlantEvaluation e0, e1;
  EvaluatePlant(*model, air, PlantInput{}, y, e0);
  EvaluatePlant(*model, stuck, PlantInput{}, y, e1);
  const Eigen::Vector3d F = e1.contact[c].force_W_n;
  ASSERT_GT(F.norm(), 1.0);
  Eigen::Matrix<double, 3, 6> J;
  const double step = 1e-7;
  for (int k = 0; k < kNumJoints; ++k) {
    StateVector a = y, b = y;
    a[k] += step;
    b[k] -= step;
    Kinematics ka, kb;
    CalcKinematics(*model, a, ka);
    CalcKinematics(*model, b, kb);
    J.col(k) = (ka.p_W_point[c] - kb.p_W_point[c]) / (2 * step);
  }
  const Vector6d lhs = MassMatrix(*model, y) * (e1.joint_acceleration - e0.joint_acceleration);
  const Vector6d rhs = J.transpose() * F;
  for (int k = 0; k < kNumJoints; ++k)
    EXPECT_NEAR(lhs[k], rhs[k], 1e-6 * std::max(1.0, rhs.norm())) << k;
}

TEST(RigidBody, ParallelActuationEquations21And22) {
  // The hip feels thigh + shank torque, the knee the shank torque (both relative to the torso).
  const auto model = LoadModel();
  StateVector y = RestState(*model, 0.0, 0.2, {0.3, 0.5, -0.2, 0.9});
  MotorAngle(y, kRightThigh) += 0.2 * model->parameters.gearbox.ratio;
  MotorAngle(y, kRightShank) -= 0.3 * model->parameters.gearbox.ratio;
  MotorAngle(y, kLeftShank) += 0.01 * model->parameters.gearbox.ratio;  // into its hardstop
  PlantEvaluation eval;
  CalcForces(*model, InitialHybridState(*model), PlantInput{}, y, eval);
  const auto& t = eval.usea;
  EXPECT_NEAR(eval.generalized_force[kRightHip],
              t[kRightThigh].link_torque_nm + t[kRightShank].link_torque_nm, 1e-12);
  EXPECT_NEAR(eval.generalized_force[kRightKnee], t[kRightShank].link_torque_nm, 1e-12);
  EXPECT_NEAR(eval.generalized_force[kLeftHip],
              t[kLeftThigh].link_torque_nm + t[kLeftShank].link_torque_nm, 1e-12);
  EXPECT_NEAR(eval.generalized_force[kLeftKnee], t[kLeftShank].link_torque_nm, 1e-12);
  EXPECT_GT(std::abs(t[kRightThigh].link_torque_nm), 1.0);  // set-up: torques are non-trivial
  EXPECT_GT(std::abs(t[kLeftShank].hardstop_torque_nm), 1.0);
  // Link angles (Eq. 2.3-2.4): theta_t = theta_h, theta_s = theta_h + theta_k.
  EXPECT_NEAR(eval.link_angle_rad[kRightShank], 0.8, 1e-15);
  EXPECT_NEAR(eval.link_angle_rad[kLeftThigh], -0.2, 1e-15);
}

}  // namespace
}  // namespace kurmet::plant
