// Steady hopping in place at one thrust level: the hopping state machine with the same
// common thrust every hop, without the fuzzy controller, so that a state machine's own
// answer to a thrust can be measured apart from any rulebase (hop tuning, issue 11). The
// differential thrust is regulated hop by hop to hold the hop velocity at zero: after each
// hop it moves by velocity_gain x v (a positive velocity raises theta_thr,diff, which slows
// the hop, the sign of Table 3.4's heuristic), so the run measures the vertical hop alone.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/hopping/hopping_state_machine.hpp"
#include "control/runner.hpp"
#include "plant/integrator.hpp"

namespace kurmet::control {

struct SteadyHoppingSettings {
  double start_height_m = 0.58;     // the held start (a motionless TOF)
  double comm_motor_rad = 40.0;     // theta_thr,comm of every hop
  double start_diff_motor_rad = 0;  // theta_thr,diff of the first hop
  // Per m/s of the last hop's velocity; 0 keeps the differential thrust fixed.
  double velocity_gain_rad_m_s = 30.0;
  int hops = 12;
};

class SteadyHoppingController final : public Controller {
 public:
  SteadyHoppingController(const HoppingParameters& parameters, const plant::PlantModel& model,
                          const SteadyHoppingSettings& settings);

  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;

  /// Every hop completed, in order.
  const std::vector<HopOutcome>& hops() const { return hops_; }

 private:
  HopThrust ThrustOf(double diff_motor_rad) const;

  HoppingStateMachine machine_;
  SteadyHoppingSettings settings_;
  double diff_motor_rad_ = 0;
  std::vector<HopOutcome> hops_;
};

struct SteadyHoppingResult {
  std::vector<HopOutcome> hops;  // those completed
  bool completed = false;        // every hop made
  bool stopped = false;          // hooks.stop_requested ended it
  std::string failure;           // why not completed (a fall, a fault)
};

/// Runs steady hopping on a fresh simulated robot of this model.
SteadyHoppingResult RunSteadyHopping(const std::shared_ptr<const plant::PlantModel>& model,
                                     const plant::IntegratorSettings& integrator,
                                     const HoppingParameters& parameters,
                                     const SteadyHoppingSettings& settings,
                                     const RunHooks& hooks = {});

}  // namespace kurmet::control
