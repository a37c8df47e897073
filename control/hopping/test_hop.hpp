// The single-cycle test hop of the training (Table 3.4): the robot starts at a TOF of the
// rule's height and velocity with its legs static in the touchdown pose, hops once with the
// given thrust on the hopping state machine, and ends at the next TOF. With a warm-up thrust
// it first makes one hop with that thrust, and the test hop starts from the TOF that hop
// ends in: the legs still swinging back from lift-off and the links ringing, as in hopping,
// which a static start never shows (the limitation Sec. 3.5 names). Only a simulated robot
// can start in motion, so this runs on one (the training's, the tests').
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "control/hopping/hopping_state_machine.hpp"
#include "plant/integrator.hpp"

namespace kurmet::control {

struct TestHopStart {
  double height_m = 0.58;
  double velocity_m_s = 0;
  std::optional<HopThrust> warm_up;  // a hop made first with this thrust
};

class TestHopController final : public Controller {
 public:
  TestHopController(const HoppingParameters& parameters, const plant::PlantModel& model,
                    const TestHopStart& start, const HopThrust& thrust);

  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;

  /// The hop, once its ending TOF was reached.
  const std::optional<HopOutcome>& outcome() const { return outcome_; }
  /// The warm-up hop, once made: its TOF is where the test hop starts.
  const std::optional<HopOutcome>& warm_up() const { return warm_up_; }

 private:
  const HoppingParameters& parameters_;
  HoppingStateMachine machine_;
  const TestHopStart start_;
  const HopThrust thrust_;
  std::optional<HopOutcome> outcome_;
  std::optional<HopOutcome> warm_up_;
};

/// The longest a test hop may take (robot time), each of its hops: far beyond a hop's 0.5 s.
inline constexpr double kTestHopMaxDuration_s = 2.0;

struct TestHopResult {
  std::optional<HopOutcome> outcome;  // empty: the hop failed
  std::optional<HopOutcome> warm_up;  // the warm-up hop, if one was asked for and made
  std::string failure;                // why (a fall, a simulation fault, no TOF in time)
};

/// Runs one test hop on a fresh simulated robot of this model.
TestHopResult RunTestHop(const std::shared_ptr<const plant::PlantModel>& model,
                         const plant::IntegratorSettings& integrator,
                         const HoppingParameters& parameters, const TestHopStart& start,
                         const HopThrust& thrust);

}  // namespace kurmet::control
