// The host-side estimators (App. C, Sec. 6.2): from each tick's sensor readings, the torso
// height (Eq. C.1), its vertical velocity (the boom pitch differenced and low-pass filtered,
// as on the robot), its horizontal velocity (Eq. C.2 on the yaw rate, differenced and
// filtered), debounced foot switches, and the touchdown / lift-off / TOF events from these.
#pragma once

#include "control/hop_events.hpp"
#include "control/low_pass_filter.hpp"
#include "control/observation.hpp"
#include "plant/plant_model.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::control {

/// The estimators' choices (the thesis gives none of these values; docs/CONTROL.md).
struct EstimatorSettings {
  // Cut-off of the second-order Butterworth filter on the differenced boom angles. One boom
  // encoder count per 1 ms tick is 1.36 m/s at the torso, so the raw difference is noise;
  // the filter delays by sqrt(2) / (2 pi f_c) at low frequency, 7.5 ms at 30 Hz.
  double velocity_cutoff_hz = 30.0;
  // A foot switch closes after this many consecutive closed readings (touchdown) ...
  int touchdown_debounce_ticks = 2;
  // ... and opens after this many open ones (lift-off). Longer, because near lift-off a
  // lightly loaded foot can drop below the switch threshold for a few ticks while it still
  // stands (docs/CONTROL.md), and a flight is always far longer.
  int liftoff_debounce_ticks = 5;
  // How the top of flight is found (control/hop_events.hpp; docs/CONTROL.md compares them).
  TofDetection tof;
};

/// Problems with the settings, each naming the field and its allowed range.
std::vector<std::string> CheckEstimatorSettings(const EstimatorSettings& settings,
                                                double control_period_s);

class HostEstimator {
 public:
  HostEstimator(const plant::PlantModel& model, const EstimatorSettings& settings = {});

  /// One tick: decodes the readings and updates every estimate and the event detector.
  Observation Update(const plant::SensorReadings& readings);

 private:
  const plant::PlantModel& model_;
  const EstimatorSettings settings_;
  const double period_s_;
  LowPassFilter elevation_rate_filter_;
  LowPassFilter yaw_rate_filter_;
  HopEventDetector events_;
  bool started_ = false;
  double previous_elevation_rad_ = 0;
  double previous_yaw_rad_ = 0;
  std::array<bool, plant::kNumLegs> contact_{};
  std::array<int, plant::kNumLegs> contact_disagreement_ticks_{};
};

}  // namespace kurmet::control
