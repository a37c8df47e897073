#include "plant/plant_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kurmet::plant {

const char* SimulationReasonName(SimulationStatus::Reason reason) {
  switch (reason) {
    case SimulationStatus::Reason::kReachedEnd:
      return "reached end";
    case SimulationStatus::Reason::kSolverFailed:
      return "solver failed";
    case SimulationStatus::Reason::kNonFiniteState:
      return "non-finite state";
    case SimulationStatus::Reason::kChattering:
      return "chattering";
  }
  return "unknown";
}

namespace {

// A sliding point whose slip velocity is below this keeps its slip direction at a tick.
constexpr double kSlipDirectionMinSpeed_m_s = 1e-6;
// More located roots than this inside one servo interval means the hybrid system chatters.
constexpr int kMaxRootsPerInterval = 500;
// Zeno guard: a point whose height crosses zero this often inside one servo interval (it
// grazes the ground as the foot rolls, carrying no force either way) has its height root
// masked until the interval ends; its mode is then committed at the tick like any other.
constexpr int kMaxHeightCrossingsPerInterval = 8;

/// The initial discrete state: initial_hybrid, with every contact point in the air if it has
/// none for this model.
HybridState CheckedHybridState(const PlantModel& model, const HybridState& initial_hybrid) {
  if (static_cast<int>(initial_hybrid.contact.size()) == model.num_contact_points) {
    return initial_hybrid;
  }
  HybridState h = InitialHybridState(model);
  h.joint_locked = initial_hybrid.joint_locked;
  return h;
}

}  // namespace

PlantSimulator::PlantSimulator(std::shared_ptr<const PlantModel> model,
                               const IntegratorSettings& integrator,
                               const StateVector& initial_state, const HybridState& initial_hybrid)
    : model_(std::move(model)),
      integrator_settings_(integrator),
      control_period_s_(model_->parameters.integration.control_period_s),
      servo_samples_per_tick_(static_cast<int>(
          std::lround(control_period_s_ / model_->parameters.position_loop.servo_period_s))),
      roots_(model_->num_contact_points),
      y_(initial_state),
      cache_(*model_, CheckedHybridState(*model_, initial_hybrid)) {
  CommitContactModes(y_, nullptr);
  integrator_ = MakeIntegrator(integrator, *this);
}

PlantSimulator::PlantSimulator(const PlantSimulator& other)
    : OdeSystem(other),
      model_(other.model_),
      integrator_settings_(other.integrator_settings_),
      control_period_s_(other.control_period_s_),
      servo_samples_per_tick_(other.servo_samples_per_tick_),
      roots_(other.roots_),
      tick_(other.tick_),
      t_s_(other.t_s_),
      y_(other.y_),
      servo_(other.servo_),
      cache_(other.cache_),
      height_masked_(other.height_masked_),
      roots_fired_(other.roots_fired_),
      integrator_(MakeIntegrator(integrator_settings_, *this)) {}

PlantSimulator::~PlantSimulator() = default;

void PlantSimulator::SetJointLocked(int joint, bool locked) {
  cache_.SetJointLocked(joint, locked);
  if (locked) JointRate(y_, joint) = 0.0;
}

bool PlantSimulator::CommitContactModes(const StateVector& y,
                                        const std::vector<int>* root_direction) {
  const bool frictionless = IsFrictionless(model_->parameters.ground);
  bool any_change = false;
  // A fixed point is reached within three passes: touchdown (or a crossing) -> stick -> slip,
  // then no change.
  for (int pass = 0; pass < 3; ++pass) {
    const PlantEvaluation& e = cache_.Forces(y);
    bool changed = false;
    for (int c = 0; c < model_->num_contact_points; ++c) {
      GuardCrossings crossings;
      if (pass == 0 && root_direction != nullptr) {
        crossings = {(*root_direction)[roots_.ContactHeight(c)],
                     (*root_direction)[roots_.StickSlip(c)]};
      }
      // The forces in e stay those of the modes at the pass's start: a point's force depends
      // on its own state only, and the cache recomputes on its next access.
      if (const auto next = NextContactPointState(
              cache_.hybrid().contact[c], e.kinematics.p_W_point[c], e.kinematics.v_W_point[c],
              e.contact[c], frictionless, crossings)) {
        cache_.SetContactPoint(c, *next);
        changed = true;
      }
    }
    if (!changed) return any_change;
    any_change = true;
  }
  return any_change;
}

EnergyBreakdown PlantSimulator::Energy() const {
  return CalcEnergy(*model_, y_, EvalForces());
}

SimulationStatus PlantSimulator::Tick(const std::array<double, kNumActuators>& setpoints) {
  const auto& p = model_->parameters;
  const double servo_period = p.position_loop.servo_period_s;
  for (int k = 0; k < servo_samples_per_tick_; ++k) {
    // The Galil samples the motor encoders and holds the current until the next sample.
    PlantInput input;
    for (int a = 0; a < kNumActuators; ++a) {
      const double measured =
          QuantizeAngle(MotorAngle(y_, a), p.sensors.motor_encoder_counts_per_rev);
      input.commanded_current_a[a] =
          ServoSample(p.position_loop, p.amplifier, servo_[a], setpoints[a], measured);
    }
    cache_.SetInput(input);
    const double t_stop = static_cast<double>(tick_) * control_period_s_ + (k + 1) * servo_period;
    SimulationStatus status = Integrate(t_stop);
    if (!status.ok()) return status;
  }
  ++tick_;
  t_s_ = time_s();
  return SimulationStatus{SimulationStatus::Reason::kReachedEnd, t_s_, {}};
}

SimulationStatus PlantSimulator::TickWithCurrents(
    const std::array<double, kNumActuators>& currents) {
  cache_.SetInput(PlantInput{currents});
  SimulationStatus status = Integrate(static_cast<double>(tick_ + 1) * control_period_s_);
  if (!status.ok()) return status;
  ++tick_;
  t_s_ = time_s();
  return status;
}

namespace {

/// Names guard r (RootLayout) for messages.
std::string RootName(const PlantModel& model, const RootLayout& roots, int r) {
  static constexpr const char* kJointName[kNumJoints] = {
      "boom yaw", "boom elevation", "right hip", "right knee", "left hip", "left knee"};
  const int per_foot = model.parameters.foot.contact_points;
  const RootLayout::Guard guard = roots.Decode(r);
  std::ostringstream s;
  switch (guard.kind) {
    case RootLayout::Kind::kContactHeight:
    case RootLayout::Kind::kStickSlip:
      s << (guard.index < per_foot ? "right" : "left") << " foot point " << guard.index % per_foot
        << (guard.kind == RootLayout::Kind::kContactHeight ? " height" : " stick/slip guard");
      break;
    case RootLayout::Kind::kHardstop:
      s << "USEA hardstop " << guard.index;
      break;
    case RootLayout::Kind::kLowerJointLimit:
    case RootLayout::Kind::kUpperJointLimit:
      s << kJointName[guard.index]
        << (guard.kind == RootLayout::Kind::kLowerJointLimit ? " lower" : " upper") << " limit";
      break;
  }
  return s.str();
}

}  // namespace

SimulationStatus PlantSimulator::Integrate(double t_stop) {
  int roots = 0;
  std::vector<int>& fired = roots_fired_;
  fired.assign(roots_.size(), 0);
  height_masked_.clear();
  while (t_s_ < t_stop) {
    AdvanceResult r = integrator_->Advance(t_s_, y_, t_stop);
    if (r.outcome == AdvanceResult::Outcome::kFailed) {
      return SimulationStatus{SimulationStatus::Reason::kSolverFailed, t_s_, r.error};
    }
    if (!y_.allFinite()) {
      std::ostringstream s;
      s << "non-finite plant state at t = " << r.t_s << " s";
      return SimulationStatus{SimulationStatus::Reason::kNonFiniteState, r.t_s, s.str()};
    }
    if (r.outcome == AdvanceResult::Outcome::kRoot) {
      t_s_ = r.t_s;
      CommitContactModes(y_, &r.root_direction);
      for (int i = 0; i < roots_.size(); ++i) fired[i] += r.root_direction[i] != 0;
      for (int c = 0; c < model_->num_contact_points; ++c) {
        const int height = roots_.ContactHeight(c);
        if (r.root_direction[height] != 0 && fired[height] == kMaxHeightCrossingsPerInterval) {
          height_masked_.push_back(c);
        }
      }
      if (++roots > kMaxRootsPerInterval) {
        const int worst =
            static_cast<int>(std::max_element(fired.begin(), fired.end()) - fired.begin());
        std::ostringstream s;
        s << "more than " << kMaxRootsPerInterval
          << " contact events in one servo period at t = " << t_s_
          << " s (chattering hybrid state; most often: " << RootName(*model_, roots_, worst) << ", "
          << fired[worst] << " times)";
        return SimulationStatus{SimulationStatus::Reason::kChattering, t_s_, s.str()};
      }
      continue;
    }
    t_s_ = t_stop;
  }
  // Discrete state is committed at the sample: consistency, and a sliding point's slip
  // direction follows its velocity (a change the cache answers with the contact forces only).
  CommitContactModes(y_, nullptr);
  const PlantEvaluation& e = cache_.Forces(y_);
  for (int c = 0; c < model_->num_contact_points; ++c) {
    ContactPointState s = cache_.hybrid().contact[c];
    if (s.mode != ContactMode::kSlip) continue;
    const Eigen::Vector2d v = e.kinematics.v_W_point[c].head<2>();
    if (v.norm() > kSlipDirectionMinSpeed_m_s) {
      s.slip_direction = v.normalized();
      cache_.SetContactPoint(c, s);
    }
  }
  cache_.Forces(y_);  // the next tick starts from them, and reading them now costs nothing
  return SimulationStatus{SimulationStatus::Reason::kReachedEnd, t_s_, {}};
}

bool PlantSimulator::Grounded() const {
  for (const ContactPointState& c : cache_.hybrid().contact) {
    if (c.mode != ContactMode::kAir) return true;
  }
  return false;
}

void PlantSimulator::Derivatives(const StateVector& y, StateVector& ydot) {
  DerivativesFromEvaluation(y, cache_.Accelerations(y, FootPoints::kGrounded), ydot);
  for (int j = 0; j < kNumJoints; ++j) {
    if (cache_.hybrid().joint_locked[j]) ydot[state_index::kJointAngle + j] = 0.0;
  }
}

void PlantSimulator::Roots(const StateVector& y, double* g) {
  RootsFromEvaluation(*model_, cache_.hybrid(), y, cache_.Forces(y), g);
  for (int c : height_masked_) g[roots_.ContactHeight(c)] = 1.0;  // no crossings until the tick
}

void PlantSimulator::AfterFixedSubstep(const StateVector& y) {
  CommitContactModes(y, nullptr);
}

void PlantSimulator::StiffLinearization(const StateVector& y, Eigen::Matrix<double, 6, 6>& M,
                                        Eigen::Matrix<double, 6, 6>& C) {
  const auto& g = model_->parameters.ground;
  const PlantEvaluation& e = cache_.Forces(y);
  const Kinematics& kin = e.kinematics;
  std::array<SpatialInertia, kNumJoints> inertia_B;
  CalcBodyInertias(*model_, kin, inertia_B);
  CalcMassMatrix(*model_, kin, inertia_B, M);
  C.setZero();
  const int per_foot = model_->parameters.foot.contact_points;
  for (int c = 0; c < model_->num_contact_points; ++c) {
    const ContactPointState& s = cache_.hybrid().contact[c];
    if (s.mode == ContactMode::kAir || e.contact[c].normal_n <= 0.0) continue;
    // Point Jacobian: joints from the base to this foot's shank.
    const int knee = c < per_foot ? kRightKnee : kLeftKnee;
    Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
    for (int j = knee; j >= 0; j = model_->parent[j]) {
      const Vector6d& S = kin.axis_B[j];
      const Eigen::Vector3d p_B = kin.R_WB.transpose() * (kin.p_W_point[c] - model_->pivot_W_m);
      J.col(j) = kin.R_WB * (S.tail<3>() + S.head<3>().cross(p_B));
    }
    Eigen::Vector3d damping(0, 0, g.normal_damping_n_s_m);
    if (s.mode == ContactMode::kStick) damping.head<2>().setConstant(g.tangential_damping_n_s_m);
    C += J.transpose() * damping.asDiagonal() * J;
  }
  // Locked joints stay out of the implicit part, as they stay out of the dynamics.
  for (int j = 0; j < kNumJoints; ++j) {
    if (!cache_.hybrid().joint_locked[j]) continue;
    C.row(j).setZero();
    C.col(j).setZero();
    M.row(j).setZero();
    M.col(j).setZero();
    M(j, j) = 1.0;
  }
}

}  // namespace kurmet::plant
