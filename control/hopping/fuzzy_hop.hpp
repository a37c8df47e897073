// Fuzzy-controlled hopping along a profile (Fig. 3.12): the hopping state machine runs the
// hops; at every TOF the on-line adaptation (Sec. 3.6) first moves the rules that were
// active for the hop just made, then the fuzzy reference steps toward the profile's desired
// height and velocity by at most the configured step (Sec. 4.3), and the fuzzy controller
// (Sec. 3.4) picks the next hop's thrust from the TOF's height and velocity and the
// reference. The robot starts held at a motionless TOF, like the thesis' drop (Sec. 3.2.1).
#pragma once

#include <optional>
#include <vector>

#include "control/controller.hpp"
#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/hop_profile.hpp"
#include "control/hopping/hopping_state_machine.hpp"

namespace kurmet::control {

/// One hop of a profile run: what the profile asked, what the fuzzy controller aimed at and
/// what the host measured (the table and --json of `kurmetctl hop`).
struct HopRecord {
  int index = 0;
  double desired_height_m = 0, desired_velocity_m_s = 0;      // the profile's
  double reference_height_m = 0, reference_velocity_m_s = 0;  // the rate-limited reference
  double height_m = 0, velocity_m_s = 0;                      // at the hop's ending TOF
  double height_error_m = 0, velocity_error_m_s = 0;          // reference minus actual
  double thrust_comm_motor_rad = 0, thrust_diff_motor_rad = 0;
  double thigh_thrust_motor_rad = 0, shank_thrust_motor_rad = 0;
  double bottom_height_m = 0;
  double peak_current_a = 0;
  bool current_saturated = false;
  bool current_folded_back = false;
  bool supply_limited = false;
  bool joint_limit_contact = false;
  bool shank_unsafe_at_liftoff = false;
  // Steady (Table 4.2): the desired value unchanged for this hop and the three before it,
  // and the reference arrived at it; transitional otherwise.
  bool steady = false;
};

struct FuzzyHopSettings {
  HopProfile profile;
  double start_height_m = 0.58;  // the held start (a motionless TOF)
  bool adapt = false;
};

/// The fuzzy half of Fig. 3.12, apart from the state machine that makes the hops: at every
/// TOF it plans the next hop (reference step, inference, thrust) and, once that hop has
/// ended, records it and adapts. Fuzzy hopping owns one; the high jump launched from hopping
/// owns one too and hands the state machine to the jumps between its hops.
class FuzzyHopPlanner {
 public:
  /// rulebase: the trained one; adaptation: the offsets to start from (same centres).
  FuzzyHopPlanner(const HoppingParameters& parameters, const fuzzy::Rulebase& rulebase,
                  const fuzzy::Adaptation& adaptation, FuzzyHopSettings settings);

  /// No hops made; the reference at the held start (settings' height, 0 m/s).
  void Reset();
  /// The thrust of the next hop after a TOF of this height and velocity.
  HopThrust PlanNextHop(double height_m, double velocity_m_s);
  /// The hop planned last has ended: its record, then (adapting) the rules it used move.
  void CompleteHop(const HopOutcome& hop);
  /// Every hop of the profile made.
  bool done() const { return static_cast<int>(hops_.size()) >= settings_.profile.total_hops(); }

  const FuzzyHopSettings& settings() const { return settings_; }
  /// Every hop completed so far.
  const std::vector<HopRecord>& hops() const { return hops_; }
  /// The adaptation as it stands (the starting one, updated after every hop if adapting).
  const fuzzy::Adaptation& adaptation() const { return adaptation_; }

 private:
  const HoppingParameters parameters_;
  const fuzzy::Rulebase trained_;
  fuzzy::Adaptation adaptation_;
  fuzzy::Rulebase applied_;  // trained_ with the adaptation's offsets
  const FuzzyHopSettings settings_;
  std::vector<HopRecord> hops_;
  HopRecord next_;                   // the hop under way: its plan
  fuzzy::Inference next_inference_;  // and the rules it used
  double reference_height_m_ = 0, reference_velocity_m_s_ = 0;
};

class FuzzyHopController final : public Controller {
 public:
  /// rulebase: the trained one; adaptation: the offsets to start from (same centres).
  FuzzyHopController(const HoppingParameters& parameters, const plant::PlantModel& model,
                     const fuzzy::Rulebase& rulebase, const fuzzy::Adaptation& adaptation,
                     FuzzyHopSettings settings);

  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;

  /// Every hop completed so far.
  const std::vector<HopRecord>& hops() const { return planner_.hops(); }
  /// The adaptation as it stands (the starting one, updated after every hop if adapting).
  const fuzzy::Adaptation& adaptation() const { return planner_.adaptation(); }

 private:
  const HoppingParameters parameters_;
  HoppingStateMachine machine_;
  FuzzyHopPlanner planner_;
};

/// Table 4.2's statistics of a run: per steady stretch of one desired value, the mean and
/// standard deviation of the actual height and velocity, and the largest errors.
struct SteadyStatistics {
  double desired_height_m = 0, desired_velocity_m_s = 0;
  int hops = 0;
  double mean_height_m = 0, sd_height_m = 0;
  double mean_velocity_m_s = 0, sd_velocity_m_s = 0;
};
struct HopRunSummary {
  int hops = 0;
  int steady_hops = 0;
  double steady_max_height_error_m = 0;
  double steady_max_velocity_error_m_s = 0;
  double transition_max_height_error_m = 0;
  double transition_max_velocity_error_m_s = 0;
  std::vector<SteadyStatistics> steady_segments;  // in profile order, one per desired value run
};
HopRunSummary SummarizeHops(const std::vector<HopRecord>& hops);

}  // namespace kurmet::control
