#include "control/scripted_hop.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "control/cubic_spline.hpp"
#include "plant/plant_simulator.hpp"

namespace kurmet::control {

using plant::kNumActuators;

ScriptedHopResult RunScriptedHop(std::shared_ptr<const plant::PlantModel> model,
                                 const ScriptedHopSettings& s,
                                 const plant::IntegratorSettings& integrator,
                                 const std::function<void(const plant::PlantSample&)>& on_sample) {
  const plant::HeldPose pose = plant::MakeHeldPose(
      *model, s.drop_torso_height_m, -s.touchdown_deflection_rad, s.touchdown_deflection_rad);
  plant::PlantSimulator sim(model, integrator, pose.state, plant::InitialHybridState(*model));
  std::array<CubicSpline, kNumActuators> motor = {CubicSpline::Hold(pose.motor_setpoints_rad[0]),
                                                  CubicSpline::Hold(pose.motor_setpoints_rad[1]),
                                                  CubicSpline::Hold(pose.motor_setpoints_rad[2]),
                                                  CubicSpline::Hold(pose.motor_setpoints_rad[3])};

  enum class Phase { kFalling, kHold, kThrust, kFlight, kDone } phase = Phase::kFalling;
  double phase_start_s = 0;
  std::optional<double> end_s;
  ScriptedHopResult result;
  result.hop_tof_height_m = std::numeric_limits<double>::quiet_NaN();
  plant::HopEventDetector detector;
  const double period = model->parameters.integration.control_period_s;

  while (true) {
    const plant::TorsoObservation o = plant::ObserveTorso(sim);
    const double t = o.t_s;
    plant::HopEvent event;
    if (detector.Update(t, o.torso_height_m, o.torso_vertical_velocity_m_s, o.feet_on_ground,
                        &event)) {
      result.events.push_back(event);
      using Kind = plant::HopEvent::Kind;
      if (event.kind == Kind::kTouchdown && phase == Phase::kFalling) {
        phase = Phase::kHold;
        phase_start_s = t;
      } else if (event.kind == Kind::kLiftoff && phase == Phase::kThrust) {
        phase = Phase::kFlight;
        for (int a = 0; a < kNumActuators; ++a) {
          motor[a] = CubicSpline(t, motor[a].Position(t), motor[a].Rate(t),
                                 pose.motor_setpoints_rad[a], s.return_time_s);
        }
      } else if (event.kind == Kind::kTof && phase == Phase::kFlight) {
        result.hop_tof_height_m = event.torso_height_m;
        phase = Phase::kDone;
        end_s = t + s.after_tof_s;
      }
    }
    if (phase == Phase::kHold && t - phase_start_s >= s.hold_s - 1e-9) {
      phase = Phase::kThrust;
      for (int a = 0; a < kNumActuators; ++a) {
        // Thigh motors thrust positive, shank motors negative (Table 3.1).
        const double thrust = plant::kUseaDirection[a] *
                              (a % 2 == 0 ? s.thigh_thrust_motor_rad : s.shank_thrust_motor_rad);
        motor[a] = CubicSpline(t, motor[a].Position(t), 0.0, motor[a].Position(t) + thrust,
                               s.thrust_time_s);
      }
    }
    if (on_sample) on_sample(plant::SamplePlant(sim));
    if ((end_s && t >= *end_s - 1e-9) || t >= s.max_duration_s - 1e-9) break;

    std::array<double, kNumActuators> setpoints{};
    for (int a = 0; a < kNumActuators; ++a) setpoints[a] = motor[a].Position(t + period);
    result.status = sim.Tick(setpoints);
    if (!result.status.ok()) break;
  }
  result.simulated_s = sim.time_s();
  result.integrator_stats = sim.integrator_stats();
  return result;
}

}  // namespace kurmet::control
