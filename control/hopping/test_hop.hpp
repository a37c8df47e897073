// The single-cycle test hop of the training (Table 3.4): the robot starts at a TOF of the
// rule's height and velocity with its legs static in the touchdown pose, hops once with the
// given thrust on the hopping state machine, and ends at the next TOF. With a warm-up thrust
// it first makes one hop with that thrust, and the test hop starts from the TOF that hop
// ends in: the legs still swinging back from lift-off and the links ringing, as in hopping,
// which a static start never shows (the limitation Sec. 3.5 names). Only a simulated robot
// can start in motion, so this runs on one (the training's, the tests'). A rule's test hops
// differ only in their thrust, which nothing uses before the test hop's THRUST: everything
// up to its touchdown (the warm-up hop, the flight) is the same for all of them, so
// TestHopsFromOneStart makes it once and starts each test hop from a copy of the run there.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "control/hopping/hopping_state_machine.hpp"
#include "control/runner.hpp"
#include "plant/integrator.hpp"
#include "plant/simulated_robot.hpp"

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

  /// The run ends (done) at the test hop's touchdown, before anything used its thrust,
  /// instead of going on; ContinueWith then makes the test hop on a copy of this controller.
  void StopBeforeThrust() { stop_before_thrust_ = true; }
  /// The test hop with this thrust, from the touchdown the run ended at (StopBeforeThrust:
  /// the run completed with no outcome; with a zero hold time the thrust is used at once and
  /// the run goes on to its outcome).
  void ContinueWith(const HopThrust& thrust);

  /// The hop, once its ending TOF was reached.
  const std::optional<HopOutcome>& outcome() const { return outcome_; }
  /// The warm-up hop, once made: its TOF is where the test hop starts.
  const std::optional<HopOutcome>& warm_up() const { return warm_up_; }

 private:
  const HoppingParameters& parameters_;
  HoppingStateMachine machine_;
  const TestHopStart start_;
  HopThrust thrust_;
  bool stop_before_thrust_ = false;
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

/// Test hops from one start with different thrusts: the run to the test hop's touchdown
/// (with the warm-up hop, if asked for) is made once, on construction, and each test hop
/// continues a copy of it (ContinueRun), bit for bit as a run from the start goes. That
/// needs a fixed-step integrator (plant::IsFixedStep) and a touchdown before the thrust is
/// used (a hold time of at least a tick); otherwise, or if the run failed before the
/// touchdown, each test hop is a whole run (RunTestHop).
class TestHopsFromOneStart {
 public:
  TestHopsFromOneStart(const std::shared_ptr<const plant::PlantModel>& model,
                       const plant::IntegratorSettings& integrator,
                       const HoppingParameters& parameters, const TestHopStart& start);
  TestHopsFromOneStart(const TestHopsFromOneStart&) = delete;  // controller_ refers to parameters_
  TestHopsFromOneStart& operator=(const TestHopsFromOneStart&) = delete;

  TestHopResult Run(const HopThrust& thrust) const;
  /// Whether the test hops continue the shared run (or are whole runs).
  bool shares_start() const { return state_.has_value(); }

 private:
  const std::shared_ptr<const plant::PlantModel> model_;
  const plant::IntegratorSettings integrator_;
  const HoppingParameters parameters_;
  const TestHopStart start_;
  plant::SimulatedRobot robot_;  // at the test hop's touchdown
  TestHopController controller_;
  std::optional<RunState> state_;  // set when the run stopped there
};

/// Runs one test hop on a fresh simulated robot of this model.
TestHopResult RunTestHop(const std::shared_ptr<const plant::PlantModel>& model,
                         const plant::IntegratorSettings& integrator,
                         const HoppingParameters& parameters, const TestHopStart& start,
                         const HopThrust& thrust);

}  // namespace kurmet::control
