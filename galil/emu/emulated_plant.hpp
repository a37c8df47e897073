// The robot behind the emulated controller: the plant simulator advanced one servo sample at
// a time with the amplifiers' currents (PlantSimulator::TickWithCurrents, its control period
// and servo period both the controller's sample), and the virtual hand that holds it still.
//
// Held (the power-up state and after khand > 0): the plant restarts in
// plant::MakeHeldPose and is not integrated; its sensors read the held pose. Released: every
// sample integrates it. A failed simulation (solver failure, non-finite state, chattering)
// freezes the plant where it was, with the reason in fault().
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_parameters.hpp"
#include "plant/plant_simulator.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::galil::emu {

/// The plant overrides that make its host tick and its servo period one sample of sample_s:
/// "integration.control_period_s=..." and "position_loop.servo_period_s=...", for
/// plant::LoadPlantParameters after the user's own.
std::vector<std::string> SamplePeriodOverrides(double sample_s);

class EmulatedPlant {
 public:
  /// parameters: validated (plant::LoadPlantParameters); starts held at pose.
  EmulatedPlant(const plant::PlantParameters& parameters, double sample_s,
                const plant::StartPose& pose);

  /// A new sample time (TM): the plant goes on from its state with the new period.
  void SetSamplePeriod(double sample_s);
  double sample_s() const { return parameters_.integration.control_period_s; }

  /// Restarts the plant held in MakeHeldPose(pose); a fault is cleared.
  void Hold(const plant::StartPose& pose);
  /// Lets go: from the next Advance the plant integrates.
  void Release() { held_ = false; }
  bool held() const { return held_; }

  /// One sample with the motor currents (plant::Actuator order); nothing while held or
  /// faulted. False when the simulation fails now (fault() says why).
  bool Advance(const std::array<double, plant::kNumActuators>& currents_a);

  const plant::PlantModel& model() const { return *model_; }
  const plant::StateVector& state() const { return simulator_->state(); }
  /// The plant's own sensors (plant::EncodeSensors), for the foot switches.
  plant::SensorReadings Readings() const;
  const std::string& fault() const { return fault_; }

 private:
  void Rebuild(const plant::StateVector& state, const plant::HybridState& hybrid);

  plant::PlantParameters parameters_;
  std::shared_ptr<const plant::PlantModel> model_;
  std::unique_ptr<plant::PlantSimulator> simulator_;
  bool held_ = true;
  std::string fault_;
};

}  // namespace kurmet::galil::emu
