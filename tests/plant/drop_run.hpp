// The drop test of Sec. 2.5.2 run through the one runner on the simulated robot, with the
// events and the settled height taken from the ground truth: what the plant's numerical and
// physical checks compare.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/drop.hpp"
#include "control/simulated_run.hpp"

namespace kurmet::plant::test {

struct TrueDrop {
  bool ok = false;
  std::string message;
  std::vector<control::HopEvent> events;  // ground truth
  double settled_torso_height_m = 0;      // ground truth, at the end
  IntegratorStats integrator_stats;
};

inline TrueDrop RunTrueDrop(std::shared_ptr<const PlantModel> model, const control::DropSpec& spec,
                            const IntegratorSettings& integrator) {
  control::DropController controller(spec);
  const control::SimulatedRun r =
      control::RunOnSimulatedRobot(std::move(model), integrator, controller);
  return TrueDrop{r.run.end == control::RunResult::End::kCompleted, r.run.message, r.true_events,
                  r.true_torso_height_m, r.integrator_stats};
}

}  // namespace kurmet::plant::test
