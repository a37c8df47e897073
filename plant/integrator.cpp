#include "plant/integrator.hpp"

#include "plant/fixed_size_vector_ops.hpp"
#include "plant/root_locator.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace kurmet::plant {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

constexpr int kStopTimeReached = ARK_TSTOP_RETURN;
static_assert(ARK_TSTOP_RETURN == CV_TSTOP_RETURN);

void ToState(N_Vector v, StateVector& y) {
  std::memcpy(y.data(), N_VGetArrayPointer(v), sizeof(double) * kNumStates);
}
void FromState(const StateVector& y, N_Vector v) {
  std::memcpy(N_VGetArrayPointer(v), y.data(), sizeof(double) * kNumStates);
}

void Check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string(what) + " failed with flag " + std::to_string(flag));
}

/// The thesis' method (Sec. 2.4): explicit Euler at a fixed step, no event location; the
/// discrete state is updated after every step.
class ExplicitEuler final : public Integrator {
 public:
  ExplicitEuler(const IntegratorSettings& s, OdeSystem& system)
      : step_s_(s.fixed_step_s), system_(system) {
    if (step_s_ <= 0) throw std::invalid_argument("explicit Euler needs fixed_step_s > 0");
  }

  AdvanceResult Advance(double t, StateVector& y, double t_stop) override {
    StateVector ydot;
    while (t < t_stop - 1e-15) {
      const double h = std::min(step_s_, t_stop - t);
      system_.Derivatives(y, ydot);
      y += h * ydot;
      t += h;
      ++stats_.rhs_evaluations;
      ++stats_.steps;
      system_.AfterFixedSubstep(y);
    }
    AdvanceResult r;
    r.t_s = t_stop;
    return r;
  }
  IntegratorStats stats() const override { return stats_; }

 private:
  double step_s_;
  OdeSystem& system_;
  IntegratorStats stats_;
};

/// Common SUNDIALS plumbing: context, state vector, scratch for callbacks, and the advance
/// loop. Roots are located here rather than by the packages' own root finders: after every
/// internal step the guards are compared with those at the step's start and a sign change
/// is located on the step's dense output (plant/root_locator.hpp). One locator serves every
/// method, and it skips the per-step bookkeeping that made SUNDIALS' root finding a third
/// of the default integrator's cost (docs/PERFORMANCE.md).
class SundialsBase : public Integrator {
 public:
  AdvanceResult Advance(double t, StateVector& y, double t_stop) override {
    FromState(y, y_);
    Restart(t, t_stop);
    if (settings_.ground_substeps > 1) {
      SetFixedStep(settings_.fixed_step_s / (system_.Grounded() ? settings_.ground_substeps : 1));
    }
    if (!settings_.locate_roots || g_start_.empty()) {
      realtype t_reached = t;
      const int flag = Evolve(t_stop, t_reached, /*one_step=*/false);
      return Finish(flag, t_reached, y);
    }
    system_.Roots(y, g_start_.data());
    double t_previous = t;
    for (;;) {
      realtype t_reached = t_previous;
      if (settings_.restep_to_roots) ToState(y_, step_start_y_);
      const int flag = Evolve(t_stop, t_reached, /*one_step=*/true);
      if (flag < 0) return Finish(flag, t_reached, y);
      ToState(y_, scratch_y_);
      system_.Roots(scratch_y_, g_end_.data());
      const RootLocation root = LocateFirstRoot(
          t_previous, g_start_, t_reached, g_end_,
          [this](double t_guard, double* g) {
            Check(DenseOutput(t_guard, y_), "dense output");
            ToState(y_, scratch_y_);
            system_.Roots(scratch_y_, g);
          },
          settings_.root_time_tolerance_s);
      stats_.guard_evaluations += root.guard_evaluations;
      if (root.found) {
        if (settings_.restep_to_roots) {
          // From the step's start again, with the root's time as the hard stop.
          FromState(step_start_y_, y_);
          Restart(t_previous, root.t_s);
          realtype t_root = t_previous;
          const int again = Evolve(root.t_s, t_root, /*one_step=*/false);
          if (again < 0) return Finish(again, t_root, y);
        } else {
          Check(DenseOutput(root.t_s, y_), "dense output");
        }
        ++stats_.root_returns;
        AdvanceResult r = Finish(0, root.t_s, y);
        r.outcome = AdvanceResult::Outcome::kRoot;
        r.root_direction = root.direction;
        return r;
      }
      if (flag == kStopTimeReached || t_reached >= t_stop) return Finish(flag, t_stop, y);
      g_start_.swap(g_end_);
      t_previous = t_reached;
    }
  }

  IntegratorStats stats() const override { return stats_; }

 protected:
  explicit SundialsBase(const IntegratorSettings& s, OdeSystem& system)
      : settings_(s), system_(system) {
    Check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = N_VNew_Serial(kNumStates, context_);
    // Fused vector operations (a Runge-Kutta stage is one combination instead of a chain of
    // N_VLinearSum calls; off by default), with fixed-length kernels for the hot ones. The
    // integrators clone y_, and the clones inherit its operations.
    Check(N_VEnableFusedOps_Serial(y_, SUNTRUE), "N_VEnableFusedOps_Serial");
    UseFixedSizeVectorOps(y_);
    N_VConst(0.0, y_);
    g_start_.resize(system.num_roots());
    g_end_.resize(system.num_roots());
  }
  ~SundialsBase() override {
    if (y_ != nullptr) N_VDestroy(y_);
    if (context_ != nullptr) SUNContext_Free(&context_);
  }

  /// Restarts the method at (t, y_) with a hard stop at t_stop: inputs are constant only
  /// until the next sample, and the discrete state may have changed.
  virtual void Restart(double t, double t_stop) = 0;
  /// Advances y_ by one internal step (one_step) or up to t_stop; returns the package flag.
  virtual int Evolve(double t_stop, realtype& t_reached, bool one_step) = 0;
  /// The dense output of the last step at t, into out.
  virtual int DenseOutput(double t, N_Vector out) = 0;
  /// The fixed step from here on (settings_.ground_substeps; MakeIntegrator admits it only for
  /// the methods that override this).
  virtual void SetFixedStep(double step_s) {
    (void)step_s;
    throw std::logic_error(settings_.name + ": no fixed step to set");
  }

  static int Rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<SundialsBase*>(user);
    ToState(y, self->scratch_y_);
    self->system_.Derivatives(self->scratch_y_, self->scratch_ydot_);
    // A NaN or infinity anywhere makes the sum non-finite (one pass, no per-element test).
    if (!std::isfinite(self->scratch_ydot_.sum())) return 1;  // recoverable: smaller step
    FromState(self->scratch_ydot_, ydot);
    ++self->stats_.rhs_evaluations;
    return 0;
  }

  AdvanceResult Finish(int flag, double t, StateVector& y) {
    AdvanceResult r;
    r.t_s = t;
    ToState(y_, y);
    if (flag < 0) {
      r.outcome = AdvanceResult::Outcome::kFailed;
      r.error = settings_.name + ": integrator failed with flag " + std::to_string(flag);
    }
    return r;
  }

  IntegratorSettings settings_;
  OdeSystem& system_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  std::vector<double> g_start_, g_end_;
  StateVector scratch_y_ = StateVector::Zero();
  StateVector scratch_ydot_ = StateVector::Zero();
  StateVector step_start_y_ = StateVector::Zero();  // for restep_to_roots
  IntegratorStats stats_;
};

class ErkIntegrator final : public SundialsBase {
 public:
  ErkIntegrator(const IntegratorSettings& s, OdeSystem& system) : SundialsBase(s, system) {
    mem_ = ERKStepCreate(&SundialsBase::Rhs, 0.0, y_, context_);
    if (mem_ == nullptr) throw std::runtime_error("ERKStepCreate failed");
    Check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
    Check(ERKStepSStolerances(mem_, s.relative_tolerance, s.absolute_tolerance),
          "ERKStepSStolerances");
    if (s.lagrange_interpolant) {
      Check(ERKStepSetInterpolantType(mem_, ARK_INTERP_LAGRANGE), "ERKStepSetInterpolantType");
    }
    if (s.classic_rk4) {
      // Kutta's classic fourth-order tableau; ARKODE has no built-in 4-stage order-4 ERK.
      const realtype c[4] = {0.0, 0.5, 0.5, 1.0};
      const realtype A[16] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1.0, 0};
      const realtype b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
      ARKodeButcherTable table =
          ARKodeButcherTable_Create(4, 4, 0, const_cast<realtype*>(c), const_cast<realtype*>(A),
                                    const_cast<realtype*>(b), nullptr);
      Check(ERKStepSetTable(mem_, table), "ERKStepSetTable");
      ARKodeButcherTable_Free(table);
    } else if (s.butcher_table >= 0) {
      Check(ERKStepSetTableNum(mem_, static_cast<ARKODE_ERKTableID>(s.butcher_table)),
            "ERKStepSetTableNum");
    }
    if (s.fixed_step_s > 0) Check(ERKStepSetFixedStep(mem_, s.fixed_step_s), "ERKStepSetFixedStep");
    Check(ERKStepSetMaxNumSteps(mem_, 1000000), "ERKStepSetMaxNumSteps");
  }
  ~ErkIntegrator() override { ERKStepFree(&mem_); }

  void Restart(double t, double t_stop) override {
    // Reset drops the stored f(t) from before the input change but keeps the step size.
    Check(ERKStepReset(mem_, t, y_), "ERKStepReset");
    Check(ERKStepSetStopTime(mem_, t_stop), "ERKStepSetStopTime");
  }
  int Evolve(double t_stop, realtype& t_reached, bool one_step) override {
    const int flag =
        ERKStepEvolve(mem_, t_stop, y_, &t_reached, one_step ? ARK_ONE_STEP : ARK_NORMAL);
    long steps = 0;
    ERKStepGetNumSteps(mem_, &steps);
    stats_.steps = steps;
    return flag;
  }
  int DenseOutput(double t, N_Vector out) override { return ERKStepGetDky(mem_, t, 0, out); }
  void SetFixedStep(double step_s) override {
    Check(ERKStepSetFixedStep(mem_, step_s), "ERKStepSetFixedStep");
  }

 private:
  void* mem_ = nullptr;
};

/// IMEX: the contact dampers are the stiff part of this plant (a light shank on 250 N s/m
/// per point gives real eigenvalues of several thousand per second while a foot sticks).
/// They go into a linear implicit part frozen at each restart (tick or root):
///   f_I(y) = [0; -M0^-1 C0 (v - v0); 0],  f_E = f - f_I,
/// so f_E + f_I is exactly the plant at every evaluation. The Newton systems
/// (I - gamma J_I) x = b reduce to (M0 + gamma C0) x_v = M0 b_v, solved with a 6x6 Cholesky
/// by a matrix-embedded SUNLinearSolver.
class ImexIntegrator final : public SundialsBase {
 public:
  ImexIntegrator(const IntegratorSettings& s, OdeSystem& system) : SundialsBase(s, system) {
    mem_ = ARKStepCreate(&ImexIntegrator::Explicit, &ImexIntegrator::Implicit, 0.0, y_, context_);
    if (mem_ == nullptr) throw std::runtime_error("ARKStepCreate failed");
    Check(ARKStepSetUserData(mem_, this), "ARKStepSetUserData");
    Check(ARKStepSStolerances(mem_, s.relative_tolerance, s.absolute_tolerance),
          "ARKStepSStolerances");
    if (s.fixed_step_s > 0) Check(ARKStepSetFixedStep(mem_, s.fixed_step_s), "ARKStepSetFixedStep");
    Check(ARKStepSetMaxNumSteps(mem_, 1000000), "ARKStepSetMaxNumSteps");
    linear_solver_ = SUNLinSolNewEmpty(context_);
    linear_solver_->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; };
    linear_solver_->ops->solve = &ImexIntegrator::Solve;
    linear_solver_->ops->free = [](SUNLinearSolver ls) {
      ls->content = nullptr;
      SUNLinSolFreeEmpty(ls);
      return 0;
    };
    linear_solver_->content = this;
    Check(ARKStepSetLinearSolver(mem_, linear_solver_, nullptr), "ARKStepSetLinearSolver");
    Check(ARKStepSetLinear(mem_, 0), "ARKStepSetLinear");  // exact: one Newton iteration
    Check(ARKStepSetDeduceImplicitRhs(mem_, SUNTRUE), "ARKStepSetDeduceImplicitRhs");
  }
  ~ImexIntegrator() override {
    ARKStepFree(&mem_);
    if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
  }

  void Restart(double t, double t_stop) override {
    // Freeze the stiff linear part at the restart state.
    ToState(y_, scratch_y_);
    system_.StiffLinearization(scratch_y_, M0_, C0_);
    v0_ = scratch_y_.segment<6>(state_index::kJointRate);
    damping_ = M0_.ldlt().solve(C0_);
    factored_gamma_ = -1.0;
    Check(ARKStepReset(mem_, t, y_), "ARKStepReset");
    Check(ARKStepSetStopTime(mem_, t_stop), "ARKStepSetStopTime");
  }
  int Evolve(double t_stop, realtype& t_reached, bool one_step) override {
    const int flag =
        ARKStepEvolve(mem_, t_stop, y_, &t_reached, one_step ? ARK_ONE_STEP : ARK_NORMAL);
    long steps = 0;
    ARKStepGetNumSteps(mem_, &steps);
    stats_.steps = steps;
    return flag;
  }
  int DenseOutput(double t, N_Vector out) override { return ARKStepGetDky(mem_, t, 0, out); }
  void SetFixedStep(double step_s) override {
    Check(ARKStepSetFixedStep(mem_, step_s), "ARKStepSetFixedStep");
  }

 private:
  void ImplicitPart(const double* y, double* f) const {
    std::memset(f, 0, sizeof(double) * kNumStates);
    Eigen::Map<const Eigen::Matrix<double, 6, 1>> v(y + state_index::kJointRate);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> a(f + state_index::kJointRate);
    a = -damping_ * (v - v0_);
  }

  static int Explicit(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<ImexIntegrator*>(user);
    const int flag = Rhs(t, y, ydot, user);
    if (flag != 0) return flag;
    double fi[kNumStates];
    self->ImplicitPart(N_VGetArrayPointer(y), fi);
    double* out = N_VGetArrayPointer(ydot);
    for (int i = 0; i < kNumStates; ++i) out[i] -= fi[i];
    return 0;
  }

  static int Implicit(realtype, N_Vector y, N_Vector ydot, void* user) {
    static_cast<ImexIntegrator*>(user)->ImplicitPart(N_VGetArrayPointer(y),
                                                     N_VGetArrayPointer(ydot));
    return 0;
  }

  static int Solve(SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* self = static_cast<ImexIntegrator*>(ls->content);
    realtype tcur = 0, gamma = 0;
    N_Vector zpred = nullptr, z = nullptr, fi = nullptr, sdata = nullptr;
    void* user = nullptr;
    if (ARKStepGetNonlinearSystemData(self->mem_, &tcur, &zpred, &z, &fi, &gamma, &sdata, &user) <
        0)
      return -1;
    if (gamma != self->factored_gamma_) {
      self->system_matrix_.compute(self->M0_ + gamma * self->C0_);
      self->factored_gamma_ = gamma;
    }
    const double* bb = N_VGetArrayPointer(b);
    double* xx = N_VGetArrayPointer(x);
    std::memcpy(xx, bb, sizeof(double) * kNumStates);
    Eigen::Map<const Eigen::Matrix<double, 6, 1>> bv(bb + state_index::kJointRate);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> xv(xx + state_index::kJointRate);
    xv = self->system_matrix_.solve(self->M0_ * bv);
    return 0;
  }

  void* mem_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  Matrix6d M0_ = Matrix6d::Identity(), C0_ = Matrix6d::Zero(), damping_ = Matrix6d::Zero();
  Eigen::Matrix<double, 6, 1> v0_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::LLT<Matrix6d> system_matrix_;
  double factored_gamma_ = -1.0;
};

/// CVODE BDF with a dense difference-quotient Jacobian. Inputs change at every tick, so the
/// multistep history is rebuilt there (CVodeReInit), as SUNDIALS prescribes for
/// discontinuities.
class CvodeIntegrator final : public SundialsBase {
 public:
  CvodeIntegrator(const IntegratorSettings& s, OdeSystem& system) : SundialsBase(s, system) {
    mem_ = CVodeCreate(CV_BDF, context_);
    if (mem_ == nullptr) throw std::runtime_error("CVodeCreate failed");
    Check(CVodeInit(mem_, &SundialsBase::Rhs, 0.0, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    Check(CVodeSStolerances(mem_, s.relative_tolerance, s.absolute_tolerance), "CVodeSStolerances");
    matrix_ = SUNDenseMatrix(kNumStates, kNumStates, context_);
    linear_solver_ = SUNLinSol_Dense(y_, matrix_, context_);
    Check(CVodeSetLinearSolver(mem_, linear_solver_, matrix_), "CVodeSetLinearSolver");
    Check(CVodeSetMaxOrd(mem_, s.max_order), "CVodeSetMaxOrd");
    Check(CVodeSetMaxNumSteps(mem_, 1000000), "CVodeSetMaxNumSteps");
  }
  ~CvodeIntegrator() override {
    CVodeFree(&mem_);
    SUNLinSolFree(linear_solver_);
    SUNMatDestroy(matrix_);
  }

  void Restart(double t, double t_stop) override {
    Check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    if (last_step_s_ > 0) CVodeSetInitStep(mem_, last_step_s_);
    Check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
    steps_before_ = stats_.steps;
  }
  int Evolve(double t_stop, realtype& t_reached, bool one_step) override {
    const int flag = CVode(mem_, t_stop, y_, &t_reached, one_step ? CV_ONE_STEP : CV_NORMAL);
    long steps = 0;
    CVodeGetNumSteps(mem_, &steps);  // since the last ReInit
    stats_.steps = steps_before_ + steps;
    CVodeGetLastStep(mem_, &last_step_s_);
    return flag;
  }
  int DenseOutput(double t, N_Vector out) override { return CVodeGetDky(mem_, t, 0, out); }

 private:
  void* mem_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  realtype last_step_s_ = 0;
  long steps_before_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorSettings& s, OdeSystem& system) {
  if (s.ground_substeps < 1) {
    throw std::invalid_argument(s.name + ": ground_substeps must be at least 1");
  }
  if (s.ground_substeps > 1 && (s.fixed_step_s <= 0 || (s.method != IntegratorMethod::kErk &&
                                                        s.method != IntegratorMethod::kArkImex))) {
    throw std::invalid_argument(s.name + ": ground_substeps needs a fixed-step ERK or IMEX method");
  }
  switch (s.method) {
    case IntegratorMethod::kExplicitEuler:
      return std::make_unique<ExplicitEuler>(s, system);
    case IntegratorMethod::kErk:
      return std::make_unique<ErkIntegrator>(s, system);
    case IntegratorMethod::kArkImex:
      return std::make_unique<ImexIntegrator>(s, system);
    case IntegratorMethod::kCvodeBdf:
      return std::make_unique<CvodeIntegrator>(s, system);
  }
  throw std::invalid_argument("unknown integrator method");
}

std::vector<std::string> IntegratorNames() {
  return {"reference",
          "erk-rk4-fixed-1ms",
          "erk-rk4-fixed-0.5ms",
          "erk-rk4-1ms-contact-0.5ms",
          "erk-zonneveld-fixed-0.25ms",
          "erk-bs3-adaptive",
          "imex-ark324-fixed-1ms",
          "imex-ark324-adaptive",
          "cvode-bdf",
          "euler-0.1ms"};
}

IntegratorSettings NamedIntegrator(const std::string& name) {
  IntegratorSettings s;
  s.name = name;
  if (name == "reference") {
    s.method = IntegratorMethod::kErk;
    s.butcher_table = ARKODE_DORMAND_PRINCE_7_4_5;
    s.relative_tolerance = 1e-10;
    s.absolute_tolerance = 1e-12;
    s.restep_to_roots = true;
  } else if (name == "erk-bs3-adaptive") {
    s.method = IntegratorMethod::kErk;
    s.butcher_table = ARKODE_BOGACKI_SHAMPINE_4_2_3;
    s.relative_tolerance = 1e-5;
    s.absolute_tolerance = 1e-7;
  } else if (name == "erk-zonneveld-fixed-0.25ms") {
    s.method = IntegratorMethod::kErk;
    s.butcher_table = ARKODE_ZONNEVELD_5_3_4;
    s.fixed_step_s = 0.25e-3;
  } else if (name == "imex-ark324-fixed-1ms") {
    s.method = IntegratorMethod::kArkImex;
    s.fixed_step_s = 1e-3;
  } else if (name == "imex-ark324-adaptive") {
    s.method = IntegratorMethod::kArkImex;
    s.relative_tolerance = 1e-5;
    s.absolute_tolerance = 1e-7;
  } else if (name == "cvode-bdf") {
    s.method = IntegratorMethod::kCvodeBdf;
    s.relative_tolerance = 1e-6;
    s.absolute_tolerance = 1e-8;
    s.max_order = 2;  // BDF orders > 2 are not A-stable; the contact modes are lightly damped
  } else if (name == "euler-0.1ms") {
    s.method = IntegratorMethod::kExplicitEuler;
    s.fixed_step_s = 1e-4;
    s.locate_roots = false;
  } else if (name == "default" || name == "erk-rk4-fixed-1ms" || name == "erk-rk4-fixed-0.5ms" ||
             name == "erk-rk4-1ms-contact-0.5ms") {
    s.method = IntegratorMethod::kErk;
    s.classic_rk4 = true;
    // ARKODE's default cubic Hermite dense output: the located roots lie on a cubic through
    // both step ends and their slopes. (The Lagrange interpolant is only linear over the
    // single step since a restart; with it the located states, the number of contact events
    // and the TOF moved with the root tolerance. docs/PERFORMANCE.md.)
    s.fixed_step_s = name == "erk-rk4-fixed-0.5ms" ? 0.5e-3 : 1e-3;
    // Two steps per tick while a foot is on the ground: there the contact dampers put
    // eigenvalues near RK4's stability limit at 1 ms, and a 1 ms step doubles to quadruples
    // the hop-to-hop scatter of the reference integrator's hopping (docs/PERFORMANCE.md).
    if (name == "default" || name == "erk-rk4-1ms-contact-0.5ms") s.ground_substeps = 2;
    if (name == "default") s.name = "erk-rk4-1ms-contact-0.5ms";
  } else if (name.rfind("erk:", 0) == 0) {
    // Experiments: erk:<ARKODE ERK table id>:<fixed step s, 0 = adaptive>[:lagrange]
    s.method = IntegratorMethod::kErk;
    std::vector<std::string> parts;
    for (std::size_t start = 0, end; start <= name.size(); start = end + 1) {
      end = name.find(':', start);
      if (end == std::string::npos) end = name.size();
      parts.push_back(name.substr(start, end - start));
    }
    if (parts.size() < 3 || parts.size() > 4 || (parts.size() == 4 && parts[3] != "lagrange")) {
      throw std::invalid_argument("integrator '" + name +
                                  "': expected erk:<table id>:<step s>[:lagrange]");
    }
    s.butcher_table = std::stoi(parts[1]);
    s.fixed_step_s = std::stod(parts[2]);
    s.lagrange_interpolant = parts.size() == 4;
  } else {
    std::string known;
    for (const auto& n : IntegratorNames()) known += " " + n;
    throw std::invalid_argument("unknown integrator '" + name + "'; known:" + known);
  }
  return s;
}

}  // namespace kurmet::plant
