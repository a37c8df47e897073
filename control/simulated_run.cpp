#include "control/simulated_run.hpp"

#include <limits>

#include "plant/simulated_robot.hpp"

namespace kurmet::control {

SimulatedRun RunOnSimulatedRobot(std::shared_ptr<const plant::PlantModel> model,
                                 const plant::IntegratorSettings& integrator,
                                 Controller& controller,
                                 const std::function<void(const plant::PlantSample&)>& on_sample,
                                 const RunSettings& settings,
                                 const std::function<bool()>& stop_requested) {
  plant::SimulatedRobot robot(model, integrator);
  SimulatedRun result;
  HopEventDetector truth(
      TofDetection{.ballistic_fit = false});  // exact velocities: the sign change
  RunHooks hooks;
  hooks.on_observation = [&](const Observation&, bool holding) {
    if (holding) return;
    plant::PlantSimulator& sim = robot.simulator();
    const plant::TorsoObservation o = plant::ObserveTorso(sim);
    HopEvent event;
    if (truth.Update(o.t_s, o.torso_height_m, o.torso_vertical_velocity_m_s, o.feet_on_ground,
                     &event)) {
      result.true_events.push_back(event);
    }
    result.true_torso_height_m = o.torso_height_m;
    if (on_sample) on_sample(plant::SamplePlant(sim));
  };
  hooks.stop_requested = stop_requested;
  result.run = RunController(robot, *model, controller, hooks, settings);
  if (robot.prepared()) result.integrator_stats = robot.simulator().integrator_stats();
  return result;
}

double FirstTofHeight(const std::vector<HopEvent>& events) {
  for (const HopEvent& e : events) {
    if (e.kind == HopEvent::Kind::kTof) return e.torso_height_m;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace kurmet::control
