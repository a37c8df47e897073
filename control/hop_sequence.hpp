// The hop sequence kind: fuzzy-controlled hopping along a profile (Fig. 3.12, Sec. 4.3) as
// a sequence kind, through the one service path. The spec carries the profile's segments,
// the rulebase and the adaptation to start from as JSON text (empty rulebase: the shipped
// configs/rulebase/nominal.json), whether to adapt on line, and the held start height. The
// controller is FuzzyHopController, wrapped to report one step record per hop completed and
// the run's summary, records and updated adaptation as its result.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/sequence_kind.hpp"

namespace kurmet::control {

/// The shipped trained rulebase, relative to the configs directory.
inline constexpr char kShippedRulebaseFile[] = "rulebase/nominal.json";

/// A spec's rulebase_json field parsed, or (empty) the shipped rulebase read; null after
/// appending the problem (naming rulebase_json) to problems.
std::shared_ptr<const fuzzy::Rulebase> PrepareRulebase(const std::string& rulebase_json,
                                                       const SequenceEnvironment& environment,
                                                       std::vector<std::string>& problems);
/// What a rulebase covers: the span of its h_o and v_o centres.
ProfileRange RulebaseRange(const fuzzy::Rulebase& rulebase);

struct HopSpec final : SequenceSpec {
  std::vector<HopSegment> segments;  // the profile; empty is refused
  std::string rulebase_json;         // empty: the shipped rulebase of the configs directory
  bool adapt = false;                // on-line adaptation (Sec. 3.6)
  std::string adaptation_json;       // the adaptation to start from; empty: none
  double start_height_m = 0.58;      // the held start (a motionless TOF)
  std::string hopping_yaml;          // the hopping configuration; empty: the configs directory's

  std::vector<SpecField> Fields() override;
  /// Loads the hopping configuration and parses the rulebase and the adaptation.
  std::vector<std::string> Prepare(const SequenceEnvironment& environment) override;
  /// The profile within the rulebase's h_o and v_o span, the start height too; the problems
  /// Prepare found.
  std::vector<std::string> Check(const plant::PlantModel& model) const override;
  std::unique_ptr<SequenceController> MakeController() const override;
  /// safety.max_hop_time_s per hop: the state machine faults on any longer hop.
  double max_robot_time_s() const override;

  /// Set by Prepare.
  struct Prepared {
    const plant::PlantModel* model = nullptr;
    HoppingParameters parameters;
    std::shared_ptr<const fuzzy::Rulebase> rulebase;
    std::shared_ptr<const fuzzy::Adaptation> adaptation;
    std::vector<std::string> problems;
  };
  std::shared_ptr<const Prepared> prepared;
};

/// The fields of a hop record, named as in the proto's HopRecord.
std::vector<ResultField> HopRecordFields(const HopRecord& record);

class HopSequenceController final : public SequenceController {
 public:
  /// spec: prepared and checked (an unprepared one makes a controller that only names its
  /// result fields).
  explicit HopSequenceController(const HopSpec& spec);

  plant::StartPose start_pose() const override;
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  /// FuzzyHopController's tick.
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;
  /// summary (SummarizeHops), hops (every record), adaptation_json (the adaptation as it
  /// stands: updated by the hops made, also after a fall).
  std::vector<ResultField> Result() const override;
  std::vector<std::vector<ResultField>> TakeSteps() override;
  std::vector<ResultField> StepFields() const override { return HopRecordFields({}); }

 private:
  std::unique_ptr<FuzzyHopController> hop_;
  std::size_t steps_taken_ = 0;
};

}  // namespace kurmet::control
