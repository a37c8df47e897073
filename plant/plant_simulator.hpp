// The sampled-data plant: the Galil servo loop and amplifiers sampled at their servo rate,
// the continuous plant integrated between samples with roots located, and the discrete
// contact state committed at ticks and roots only.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "plant/integrator.hpp"
#include "plant/plant_dynamics.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"
#include "plant/servo.hpp"
#include "plant/simulation_status.hpp"

namespace kurmet::plant {

/// Brings the discrete contact state in line with the continuous state: touchdown below
/// the ground, lift-off above it, break-away outside the static friction cone, sticking
/// when a sliding point's slip velocity has reversed. Idempotent. forces_current says that
/// scratch already holds CalcForces at (y, hybrid). On return scratch holds CalcForces at
/// y for the committed modes, evaluated without input. Returns true if any mode changed.
bool CommitContactModes(const PlantModel& model, const StateVector& y, HybridState& hybrid,
                        PlantEvaluation& scratch, bool forces_current,
                        const std::vector<int>* root_direction);

class PlantSimulator final : private OdeSystem {
 public:
  PlantSimulator(std::shared_ptr<const PlantModel> model, const IntegratorSettings& integrator,
                 const StateVector& initial_state, const HybridState& initial_hybrid);
  ~PlantSimulator() override;
  PlantSimulator(const PlantSimulator&) = delete;
  PlantSimulator& operator=(const PlantSimulator&) = delete;

  /// One host tick: the servo loop tracks motor_setpoints_rad (motor side) and the plant
  /// advances by the control period.
  SimulationStatus Tick(const std::array<double, kNumActuators>& motor_setpoints_rad);

  /// One host tick with the amplifier current commands given directly (servo bypassed);
  /// for actuator-level tests and open-loop experiments.
  SimulationStatus TickWithCurrents(const std::array<double, kNumActuators>& currents_a);

  double time_s() const { return static_cast<double>(tick_) * control_period_s_; }
  long tick_count() const { return tick_; }
  const StateVector& state() const { return y_; }
  const HybridState& hybrid() const { return hybrid_; }
  const PlantInput& input() const { return input_; }
  const PlantModel& model() const { return *model_; }
  const std::array<ServoState, kNumActuators>& servo() const { return servo_; }
  IntegratorStats integrator_stats() const { return integrator_->stats(); }

  /// Evaluates forces and accelerations at the current state and input.
  const PlantEvaluation& Evaluate();
  EnergyBreakdown Energy();

  /// Test fixtures: lock or release a joint (a locked joint keeps its angle, zero rate).
  void SetJointLocked(int joint, bool locked);

 private:
  SimulationStatus Integrate(double t_stop);
  // Forces at y, reused while neither y nor the modes changed; a new input recomputes only
  // the motor terms.
  void Forces(const StateVector& y, bool grounded_points_only = false);
  // Call after any contact mode may have changed.
  void ContactModesChanged() { grounded_ = FindGroundedFootPoints(*model_, hybrid_); }
  void Commit(const StateVector& y);
  void ApplyRoots(const std::vector<int>& direction);

  // OdeSystem
  void Derivatives(const StateVector& y, StateVector& ydot) override;
  int num_roots() const override { return roots_.size(); }
  void Roots(const StateVector& y, double* g) override;
  void AfterFixedSubstep(const StateVector& y) override;
  void StiffLinearization(const StateVector& y, Eigen::Matrix<double, 6, 6>& M,
                          Eigen::Matrix<double, 6, 6>& C) override;

  std::shared_ptr<const PlantModel> model_;
  double control_period_s_;
  int servo_samples_per_tick_;
  RootLayout roots_;
  long tick_ = 0;
  double t_s_ = 0;
  StateVector y_;
  HybridState hybrid_;
  PlantInput input_;
  std::array<ServoState, kNumActuators> servo_{};
  PlantEvaluation eval_;
  StateVector forces_y_ = StateVector::Zero();
  bool forces_valid_ = false;             // eval_ holds CalcForces at forces_y_ and hybrid_
  bool motor_terms_valid_ = false;        // ... and its motor terms are for input_
  bool forces_all_points_ = false;        // ... and every foot point moved, not only those down
  GroundedFootPoints grounded_;           // of hybrid_
  std::vector<char> height_root_masked_;  // Zeno guard, per contact point, per servo interval
  std::vector<int> roots_fired_;          // per root, in the current servo interval
  std::unique_ptr<Integrator> integrator_;
};

}  // namespace kurmet::plant
