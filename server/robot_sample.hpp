// One telemetry sample as the control thread takes it: ground truth and/or the host's
// observation (decoded sensors and estimates), shared read-only between every stream that
// receives it (no copy per subscriber).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "control/observation.hpp"
#include "plant/plant_sample.hpp"

namespace kurmet::server {

struct RobotSample {
  double t_s = 0;         // robot time since the sequence started
  std::string operation;  // the sequence's Operation name
  bool motors_holding = false;
  std::optional<plant::PlantSample> ground_truth;
  std::optional<control::Observation> sensors;
};

using SharedSample = std::shared_ptr<const RobotSample>;

}  // namespace kurmet::server
