// A controller run on a simulated robot through the one runner, with the hop events also
// detected from the ground truth: what the workbench, the tests and the benchmarks need
// beyond the host's view. The controller itself still sees only its observations.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "control/runner.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_sample.hpp"

namespace kurmet::control {

struct SimulatedRun {
  RunResult run;                      // the host's view: end, events, time
  std::vector<HopEvent> true_events;  // the same events from the simulator's state
  double true_torso_height_m = 0;     // the simulator's at the last observation
  plant::IntegratorStats integrator_stats;
};

/// on_sample (optional) receives the ground truth at every tick, t = 0 first; stop_requested
/// (optional) is the runner's stop request.
SimulatedRun RunOnSimulatedRobot(
    std::shared_ptr<const plant::PlantModel> model, const plant::IntegratorSettings& integrator,
    Controller& controller, const std::function<void(const plant::PlantSample&)>& on_sample = {},
    const RunSettings& settings = {}, const std::function<bool()>& stop_requested = {});

/// The first top of flight among the events (NaN if none): the height a drop or a scripted
/// hop reaches.
double FirstTofHeight(const std::vector<HopEvent>& events);

}  // namespace kurmet::control
