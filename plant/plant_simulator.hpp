// The sampled-data plant: the Galil servo loop and amplifiers sampled at their servo rate,
// the continuous plant integrated between samples with roots located, and the discrete
// contact state committed at ticks and roots only.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "plant/force_cache.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_dynamics.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"
#include "plant/servo.hpp"
#include "plant/simulation_status.hpp"

namespace kurmet::plant {

class PlantSimulator final : private OdeSystem {
 public:
  PlantSimulator(std::shared_ptr<const PlantModel> model, const IntegratorSettings& integrator,
                 const StateVector& initial_state, const HybridState& initial_hybrid);
  ~PlantSimulator() override;
  /// The simulation at the same tick in the same state, continuous, discrete and cached,
  /// with a new integrator of the same settings (its statistics count from zero). With a
  /// fixed-step integrator (IsFixedStep) the copy, ticked alike, goes on bit for bit as the
  /// original does; an adaptive one starts from its first step size again, so the copy
  /// goes on only within the integrator's tolerance.
  PlantSimulator(const PlantSimulator& other);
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
  const HybridState& hybrid() const { return cache_.hybrid(); }
  /// Whether a foot point is on the ground (sticking or sliding): the integrator's contact step.
  bool Grounded() const override;
  const PlantInput& input() const { return cache_.input(); }
  const PlantModel& model() const { return *model_; }
  const std::array<ServoState, kNumActuators>& servo() const { return servo_; }
  IntegratorStats integrator_stats() const { return integrator_->stats(); }
  const ForceCacheStats& force_cache_stats() const { return cache_.stats(); }

  /// The forces at the current state and input, every foot point visited (ForceCache::Forces):
  /// after a tick already computed, so reading them costs a comparison. joint_acceleration
  /// is not current; EvalAccelerations() is.
  const PlantEvaluation& EvalForces() const { return cache_.Forces(y_); }
  /// EvalForces() and the joint accelerations at the current state.
  const PlantEvaluation& EvalAccelerations() const { return cache_.Accelerations(y_); }
  /// The mechanical energy at the current state, from EvalForces().
  EnergyBreakdown Energy() const;

  /// Test fixtures: lock or release a joint (a locked joint keeps its angle, zero rate).
  void SetJointLocked(int joint, bool locked);

 private:
  SimulationStatus Integrate(double t_stop);
  // Brings every contact point in line with the state y by NextContactPointState, repeated
  // until no point changes; after a located root its first pass also takes the guards'
  // crossings (root_direction, by RootLayout). Returns true if any point changed.
  bool CommitContactModes(const StateVector& y, const std::vector<int>* root_direction);

  // OdeSystem
  void Derivatives(const StateVector& y, StateVector& ydot) override;
  int num_roots() const override { return roots_.size(); }
  void Roots(const StateVector& y, double* g) override;
  void AfterFixedSubstep(const StateVector& y) override;
  void StiffLinearization(const StateVector& y, Eigen::Matrix<double, 6, 6>& M,
                          Eigen::Matrix<double, 6, 6>& C) override;

  std::shared_ptr<const PlantModel> model_;
  IntegratorSettings integrator_settings_;
  double control_period_s_;
  int servo_samples_per_tick_;
  RootLayout roots_;
  long tick_ = 0;
  double t_s_ = 0;
  StateVector y_;
  std::array<ServoState, kNumActuators> servo_{};
  // The discrete state, the input and the forces evaluated from them; reading the forces
  // updates what is stale, hence mutable.
  mutable ForceCache cache_;
  std::vector<int> height_masked_;  // Zeno guard: points whose height root is masked until the tick
  std::vector<int> roots_fired_;    // per root, in the current servo interval
  std::unique_ptr<Integrator> integrator_;
};

}  // namespace kurmet::plant
