#include "galil/emu/emulated_plant.hpp"

#include <cstdio>

#include "plant/held_pose.hpp"
#include "plant/sensors.hpp"

namespace kurmet::galil::emu {
namespace {

/// The plant's production integrator (plant/integrator.cpp "default": classic RK4 at a fixed
/// step), with one step per servo sample in the air and two while a foot is on the ground.
plant::IntegratorSettings SampleIntegrator(double sample_s) {
  plant::IntegratorSettings s = plant::NamedIntegrator("default");
  s.fixed_step_s = sample_s;
  return s;
}

}  // namespace

std::vector<std::string> SamplePeriodOverrides(double sample_s) {
  char value[64];
  std::snprintf(value, sizeof value, "%.17g", sample_s);
  return {std::string("integration.control_period_s=") + value,
          std::string("position_loop.servo_period_s=") + value};
}

EmulatedPlant::EmulatedPlant(const plant::PlantParameters& parameters, double sample_s,
                             const plant::StartPose& pose)
    : parameters_(parameters) {
  parameters_.integration.control_period_s = sample_s;
  parameters_.position_loop.servo_period_s = sample_s;
  model_ = std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(parameters_));
  Hold(pose);
}

void EmulatedPlant::Rebuild(const plant::StateVector& state, const plant::HybridState& hybrid) {
  simulator_ = std::make_unique<plant::PlantSimulator>(
      model_, SampleIntegrator(parameters_.integration.control_period_s), state, hybrid);
}

void EmulatedPlant::SetSamplePeriod(double sample_s) {
  const plant::StateVector state = simulator_->state();
  const plant::HybridState hybrid = simulator_->hybrid();
  parameters_.integration.control_period_s = sample_s;
  parameters_.position_loop.servo_period_s = sample_s;
  model_ = std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(parameters_));
  Rebuild(state, hybrid);
}

void EmulatedPlant::Hold(const plant::StartPose& pose) {
  const plant::HeldPose held = plant::MakeHeldPose(*model_, pose);
  Rebuild(held.state, plant::InitialHybridState(*model_));
  held_ = true;
  fault_.clear();
}

bool EmulatedPlant::Advance(const std::array<double, plant::kNumActuators>& currents_a) {
  if (held_ || !fault_.empty()) return true;
  const plant::SimulationStatus status = simulator_->TickWithCurrents(currents_a);
  if (status.ok()) return true;
  fault_ = status.message.empty() ? plant::SimulationReasonName(status.reason) : status.message;
  return false;
}

plant::SensorReadings EmulatedPlant::Readings() const {
  return plant::EncodeSensors(*model_, simulator_->time_s(), simulator_->state(),
                              simulator_->EvalForces());
}

}  // namespace kurmet::galil::emu
