// A scripted hop with fixed thrusts: the benchmark and regression scenario for the plant
// until the hopping state machine lands. Dropped from a height in the touchdown pose, it
// holds after touchdown, thrusts both legs with cubic-spline motor moves, returns the motors
// to the touchdown pose after lift-off and ends shortly after the next top of flight.
// Triggers use the simulator's ground truth (not the sensors).
#pragma once

#include <functional>
#include <memory>

#include "plant/drop_test.hpp"

namespace kurmet::control {

struct ScriptedHopSettings {
  double drop_torso_height_m = 0.60;
  double touchdown_deflection_rad = 0.26;  // Table 3.2 theta_defl (virtual leg vertical)
  double hold_s = 0.060;                   // Table 3.2 T_hd
  double thrust_time_s = 0.150;            // Table 3.2 T_thr
  double thigh_thrust_motor_rad = 60.0;    // fixed thrust angles, motor side
  double shank_thrust_motor_rad = 60.0;
  double return_time_s = 0.200;  // back to the touchdown pose after lift-off
  double max_duration_s = 3.0;
  double after_tof_s = 0.050;  // keep simulating this long past the hop's TOF
};

struct ScriptedHopResult {
  plant::SimulationStatus status;
  std::vector<plant::HopEvent> events;
  double hop_tof_height_m = 0;  // TOF after the thrust (NaN if none was reached)
  double simulated_s = 0;
  plant::IntegratorStats integrator_stats;
};

ScriptedHopResult RunScriptedHop(
    std::shared_ptr<const plant::PlantModel> model, const ScriptedHopSettings& settings,
    const plant::IntegratorSettings& integrator,
    const std::function<void(const plant::PlantSample&)>& on_sample = {});

}  // namespace kurmet::control
