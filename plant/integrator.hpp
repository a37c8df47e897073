// Integrators for the hybrid plant between control ticks.
//
// The host control runs at 1 kHz with inputs held constant between ticks, so every
// integration starts afresh at a tick (or at a located root): Advance() resets the method at
// (t, y), sets a hard stop time at the end of the interval, and returns early when a root
// function changes sign. The caller then changes the discrete state and calls Advance()
// again. See docs/ARCHITECTURE.md and docs/PERFORMANCE.md for how the default was chosen.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant/plant_state.hpp"

namespace kurmet::plant {

/// The continuous system an integrator advances; implemented by the plant simulator.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual void Derivatives(const StateVector& y, StateVector& ydot) = 0;
  virtual int num_roots() const = 0;
  virtual void Roots(const StateVector& y, double* g) = 0;
  /// Called after every internal step by fixed-step methods that do not locate roots
  /// (the thesis' explicit Euler): the discrete state is updated there, as DynaMechs did.
  virtual void AfterFixedSubstep(const StateVector& y) { (void)y; }
  /// Linear implicit part for IMEX methods: the mass matrix M and the contact damping C
  /// (generalised coordinates), linearised at y.
  virtual void StiffLinearization(const StateVector& y, Eigen::Matrix<double, 6, 6>& M,
                                  Eigen::Matrix<double, 6, 6>& C) = 0;
  /// Whether a foot point is on the ground (sticking or sliding) in the current discrete
  /// state: the fixed-step methods with a contact step take it then.
  virtual bool Grounded() const = 0;
};

enum class IntegratorMethod {
  kExplicitEuler,  // the thesis' method (Sec. 2.4): fixed step, no event location
  kErk,            // ARKODE ERKStep, fixed or adaptive
  kArkImex,        // ARKODE ARKStep, stiff contact terms implicit (linear, frozen per restart)
  kCvodeBdf,       // CVODE BDF with a dense difference-quotient Jacobian
};

struct IntegratorSettings {
  std::string name;
  IntegratorMethod method = IntegratorMethod::kErk;
  double fixed_step_s = 0;  // 0: adaptive with the tolerances below
  // ERK and IMEX at a fixed step: fixed_step_s / ground_substeps while a foot point is on the
  // ground (1: fixed_step_s throughout). Chosen at every restart from the discrete state, so
  // the steps still depend on the state alone.
  int ground_substeps = 1;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  int butcher_table = -1;             // ARKODE table id; -1: the method's default
  bool classic_rk4 = false;           // ERK: the classic 4-stage RK4 tableau (fixed step only)
  bool lagrange_interpolant = false;  // ARKODE: Lagrange dense output instead of Hermite
  bool locate_roots = true;
  // Roots of the guards are located to this time (plant/root_locator.hpp).
  double root_time_tolerance_s = 1e-10;
  // Restart at a root from a step integrated again to the root's time instead of from the
  // dense output there. The dense output's error (O(h^5) for Dormand-Prince's quartic
  // interpolant) otherwise enters the state at every event and dominates the reference's
  // energy error with dissipation off (figures in docs/PERFORMANCE.md). It costs a step per
  // event, and for RK4 at a fixed 1 ms the short re-step lands the events differently without
  // making the hop more accurate, so only the reference does it.
  bool restep_to_roots = false;
  int max_order = 5;  // CVODE
};

/// The named configurations: "reference" (tight adaptive DP5, for accuracy checks) and the
/// ones the benchmark compares; "default" is the production choice, chosen by measurement
/// (docs/PERFORMANCE.md): classic RK4 at a fixed step, one step per control tick in flight
/// and two while a foot is on the ground, with roots located on ARKODE's cubic Hermite dense
/// output.
IntegratorSettings NamedIntegrator(const std::string& name);
std::vector<std::string> IntegratorNames();

/// The fixed-step methods carry nothing from one Advance to the next but their statistics:
/// each Advance restarts them from the state, and their steps do not depend on earlier ones.
/// The adaptive ones keep their step size (CVODE its last step) across restarts.
inline bool IsFixedStep(const IntegratorSettings& s) {
  return s.fixed_step_s > 0 && s.method != IntegratorMethod::kCvodeBdf;
}

struct AdvanceResult {
  enum class Outcome { kReachedStop, kRoot, kFailed } outcome = Outcome::kReachedStop;
  double t_s = 0;
  std::vector<int> root_direction;  // per root: 0, +1 (g rising) or -1 (g falling)
  std::string error;
};

struct IntegratorStats {
  long rhs_evaluations = 0;
  long steps = 0;
  long root_returns = 0;
  long guard_evaluations = 0;  // guard evaluations spent locating roots
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Integrates y from t to t_stop (never past it), or to the first root.
  virtual AdvanceResult Advance(double t, StateVector& y, double t_stop) = 0;
  virtual IntegratorStats stats() const = 0;
};

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorSettings& settings, OdeSystem& system);

}  // namespace kurmet::plant
