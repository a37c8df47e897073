// Dynamics of the KURMET plant as functions of (model, hybrid state, input, state):
// the flow (right-hand side), the guards (root functions) and the energy.
//
// The rigid-body tree is evaluated in the boom frame B with spatial vectors about the boom
// pivot (Featherstone, RBDA ch. 2): the composite-rigid-body algorithm gives the mass matrix,
// recursive Newton-Euler the bias forces, both written out for this tree and its zeros (see
// Kinematics); a block solve by the legs' structure gives q''. tests/plant/
// dynamics_oracle_test.cpp checks them against the general algorithms in world coordinates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "plant/ground_contact.hpp"
#include "plant/incremental_sincos.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"
#include "plant/spatial_algebra.hpp"
#include "plant/usea.hpp"

namespace kurmet::plant {

inline constexpr int kMaxContactPoints = 62;

/// Positions, orientations and velocities of the tree.
///
/// The dynamics is evaluated in the boom frame B with spatial vectors about the boom pivot:
/// there the boom + torso inertia is constant, the hips lie on the x axis and every leg
/// joint turns about x. The equations are those of world coordinates rotated and shifted by
/// one fixed transform at the instant, which preserves every cross product, so nothing else
/// changes. Contact points are also given in world coordinates for the ground model.
struct Kinematics {
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  // boom frame orientation in world
  std::array<Eigen::Vector3d, kNumJoints> p_B_body;    // body frame origin in B (from pivot)
  std::array<Vector6d, kNumJoints> axis_B;             // joint spatial axis (about the pivot)
  std::array<Vector6d, kNumJoints> velocity_B;         // body spatial velocity
  // Leg bodies: cosine and sine of the absolute link angle about B's x axis (the body's
  // orientation in B is Rx(angle) * R_B_zscrew; the boom's is the identity); unused for the
  // boom joints.
  std::array<double, kNumJoints> cos_link_angle{}, sin_link_angle{};
  std::array<Eigen::Vector3d, kMaxContactPoints> p_W_point;
  std::array<Eigen::Vector3d, kMaxContactPoints> v_W_point;  // see CalcKinematics
  // Workspace: the sine and cosine of each joint angle, anchored at a recent evaluation.
  std::array<IncrementalSinCos, kNumJoints> sincos;
};

/// Everything one evaluation of the plant computes; reused as a workspace.
struct PlantEvaluation {
  Kinematics kinematics;
  std::array<double, kNumActuators> link_angle_rad{};  // theta_t = theta_h, theta_s = h + k
  std::array<double, kNumActuators> link_rate_rad_s{};
  std::array<UseaTorques, kNumActuators> usea{};
  std::array<double, kNumActuators> armature_current_a{};  // within the supply's limits
  std::array<double, kNumActuators> gearbox_torque_nm{};   // motor side
  std::array<double, kNumActuators> motor_acceleration_rad_s2{};
  std::array<double, kNumJoints> joint_limit_torque_nm{};
  std::array<ContactForce, kMaxContactPoints> contact{};
  // Each foot's resultant: the sum of its point forces and their moment about W's origin.
  std::array<Eigen::Vector3d, kNumLegs> foot_force_W_n{};
  std::array<Eigen::Vector3d, kNumLegs> foot_moment_W_nm{};
  Vector6d generalized_force = Vector6d::Zero();  // actuators, limits, damping (no contact)
  Vector6d joint_acceleration = Vector6d::Zero();
};

/// Link angles of the four actuated links relative to the torso (Eq. 2.3-2.4).
void LinkAngles(const StateVector& y, std::array<double, kNumActuators>& angle,
                std::array<double, kNumActuators>& rate);

/// The foot points on the ground, by leg, in increasing index order: all the right-hand
/// side needs to move (the guards need every point's height, a touchdown its position).
/// Valid for the hybrid state it was found from, until a contact mode changes.
struct GroundedFootPoints {
  std::array<int, kMaxContactPoints> index{};
  std::array<int, kNumLegs + 1> leg_begin{};  // leg l: index[leg_begin[l], leg_begin[l + 1])
};
GroundedFootPoints FindGroundedFootPoints(const PlantModel& model, const HybridState& hybrid);

/// Kinematics only (positions, velocities, contact points). With a hybrid state, contact
/// point velocities are computed only for points on the ground (the others are left as
/// they were); without one, for all points. With `only`, just the listed (grounded) points
/// move; the others' positions and velocities are left as they were.
void CalcKinematics(const PlantModel& model, const StateVector& y, Kinematics& kin,
                    const HybridState* hybrid = nullptr, const GroundedFootPoints* only = nullptr);

/// Solves M x = b exploiting the tree's structure: the two legs couple only through the
/// boom (2x2 blocks and a 2x2 Schur complement).
Vector6d SolveMassMatrix(const Matrix6d& M, const Vector6d& b);

/// Forces (no mass matrix): USEA, motors, limits, contact. With `only` (the grounded points
/// of hybrid), the points in the air are not visited: their positions, velocities and
/// contact forces are left as they were (the right-hand side reads none of them).
void CalcForces(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                const StateVector& y, PlantEvaluation& eval,
                const GroundedFootPoints* only = nullptr);

/// The ground-contact part of CalcForces: every foot point's force and each foot's resultant,
/// from the kinematics already in eval. A change of a contact point's state that moves no
/// body (a sliding point's new slip direction) needs only this.
void CalcContactForces(const PlantModel& model, const HybridState& hybrid, PlantEvaluation& eval,
                       const GroundedFootPoints* only = nullptr);

/// The input-dependent part of CalcForces: armature currents (within the supply's voltage
/// and each leg's current and power limit, dc_motor.hpp) and motor accelerations, from the
/// gearbox torques already in eval. Everything else CalcForces computes
/// does not depend on the input, so a new amplifier command needs only this.
void CalcMotorTerms(const PlantModel& model, const PlantInput& input, const StateVector& y,
                    PlantEvaluation& eval);

/// The power leg's supply gives its two motors at the armature currents in eval (CalcForces
/// at y): at most the leg's limit.
double LegSupplyPower(const PlantModel& model, const StateVector& y, const PlantEvaluation& eval,
                      int leg);

/// Full evaluation including accelerations.
void EvaluatePlant(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                   const StateVector& y, PlantEvaluation& eval);

/// Accelerations from the forces already in eval (CalcForces at the same y and hybrid).
void CalcAccelerations(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                       PlantEvaluation& eval);
void DerivativesFromEvaluation(const StateVector& y, const PlantEvaluation& eval,
                               StateVector& ydot);

/// y' = f(y) for the integrator; eval is scratch space.
void CalcDerivatives(const PlantModel& model, const HybridState& hybrid, const PlantInput& input,
                     const StateVector& y, PlantEvaluation& eval, StateVector& ydot);

/// The guards (RootLayout(model.num_contact_points).size() of them, laid out as RootLayout
/// says) from the forces already in eval (CalcForces at the same y and hybrid): per contact
/// point its height and its stick/slip guard, per USEA its hardstop gap, per leg joint its
/// distance to each limit.
void RootsFromEvaluation(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                         const PlantEvaluation& eval, double* g);

/// Mass matrix M(q) and bias h(q, q') (gravity, Coriolis and external contact forces
/// moved to the left side: M q'' + h = tau).
void CalcBodyInertias(const PlantModel& model, const Kinematics& kin,
                      std::array<SpatialInertia, kNumJoints>& inertia_B);
void CalcMassMatrix(const PlantModel& model, const Kinematics& kin,
                    const std::array<SpatialInertia, kNumJoints>& inertia_B, Matrix6d& M);
Vector6d CalcBiasForces(const PlantModel& model, const Kinematics& kin,
                        const std::array<SpatialInertia, kNumJoints>& inertia_B,
                        const StateVector& y,
                        const std::array<Vector6d, kNumJoints>& external_force_B);

/// The bias forces of the free tree at state y (gravity and Coriolis, no contact): the
/// generalised forces that hold it when q'' = 0. At zero rates, the gravity load.
Vector6d CalcBiasForces(const PlantModel& model, const StateVector& y);

struct EnergyBreakdown {
  double kinetic_j = 0;  // links and motors
  double gravity_j = 0;  // relative to z = 0
  double elastic_j = 0;  // USEA springs, hardstops, joint limits, ground springs
  double total_j() const { return kinetic_j + gravity_j + elastic_j; }
};
/// The energy at y from the forces in eval: CalcForces at y with every foot point visited
/// (the ground springs' energy is summed over all points; the input does not matter).
EnergyBreakdown CalcEnergy(const PlantModel& model, const StateVector& y,
                           const PlantEvaluation& eval);
/// The same, evaluating the forces into the workspace eval first.
EnergyBreakdown CalcEnergy(const PlantModel& model, const HybridState& hybrid, const StateVector& y,
                           PlantEvaluation& eval);

/// Torso height h and horizontal velocity v of App. C (Eq. C.1-C.2, with L + l/2 from the
/// model; NOTES.md).
double TorsoHeight(const PlantModel& model, double boom_elevation_rad);
double TorsoHorizontalVelocity(const PlantModel& model, double boom_elevation_rad,
                               double boom_yaw_rate_rad_s);

}  // namespace kurmet::plant
