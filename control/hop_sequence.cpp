#include "control/hop_sequence.hpp"

#include <exception>

#include "control/fuzzy/rulebase_file.hpp"
#include "plant/config_location.hpp"

namespace kurmet::control {
namespace {

// Before Prepare has loaded the hopping configuration, the shipped per-hop bound.
constexpr double kDefaultMaxHopTime_s = HopSafetyParameters{}.max_hop_time_s;

std::vector<SpecField> SegmentFields(HopSegment& s) {
  return {{"hops", &s.hops}, {"height_m", &s.height_m}, {"velocity_m_s", &s.velocity_m_s}};
}

std::vector<ResultField> SummaryFields(const HopRunSummary& s) {
  return {{"hops", s.hops},
          {"steady_hops", s.steady_hops},
          {"steady_max_height_error_m", s.steady_max_height_error_m},
          {"steady_max_velocity_error_m_s", s.steady_max_velocity_error_m_s},
          {"transition_max_height_error_m", s.transition_max_height_error_m},
          {"transition_max_velocity_error_m_s", s.transition_max_velocity_error_m_s}};
}

int TotalHops(const std::vector<HopSegment>& segments) {
  HopProfile profile{segments};
  return profile.total_hops();
}

}  // namespace

std::shared_ptr<const fuzzy::Rulebase> PrepareRulebase(const std::string& rulebase_json,
                                                       const SequenceEnvironment& environment,
                                                       std::vector<std::string>& problems) {
  try {
    if (rulebase_json.empty()) {
      return std::make_shared<fuzzy::Rulebase>(fuzzy::ReadRulebaseFile(
          plant::FindConfigFile(kShippedRulebaseFile, environment.config_dir)));
    }
    return std::make_shared<fuzzy::Rulebase>(
        fuzzy::ParseRulebaseJson(rulebase_json, "rulebase_json"));
  } catch (const std::exception& e) {
    problems.push_back(rulebase_json.empty()
                           ? std::string("rulebase_json: empty, and the shipped rulebase "
                                         "cannot be read: ") +
                                 e.what()
                           : std::string(e.what()));
  }
  return nullptr;
}

ProfileRange RulebaseRange(const fuzzy::Rulebase& rulebase) {
  const auto& c = rulebase.centres().centres;
  ProfileRange range;
  range.min_height_m = c[0].front();
  range.max_height_m = c[0].back();
  range.min_velocity_m_s = c[1].front();
  range.max_velocity_m_s = c[1].back();
  return range;
}

std::vector<SpecField> HopSpec::Fields() {
  return {
      {"segments", ListOf(segments, &SegmentFields)},
      {"rulebase_json", &rulebase_json, "rulebase",
       "Rulebase JSON file (default: the server's configs/rulebase/nominal.json)"},
      {"adapt", &adapt, "adapt", "Adapt the rulebase on line (Sec. 3.6)"},
      {"adaptation_json", &adaptation_json},
      {"start_height_m", &start_height_m, "start-height",
       "Torso height of the held start, a motionless TOF (m)"},
      {"hopping_yaml", &hopping_yaml, "hopping",
       "Hopping configuration YAML file (a `kurmetctl tune hop` result; default: the server's "
       "configs/control/hopping.yaml)"},
  };
}

std::vector<std::string> HopSpec::Prepare(const SequenceEnvironment& environment) {
  auto p = std::make_shared<Prepared>();
  p->model = environment.model;
  try {
    p->parameters = hopping_yaml.empty()
                        ? LoadHoppingParameters(DefaultHoppingConfigPath(environment.config_dir))
                        : ParseHoppingParameters(hopping_yaml, "hopping_yaml");
  } catch (const std::exception& e) {
    p->problems.push_back(
        std::string(hopping_yaml.empty() ? "hopping configuration: " : "hopping_yaml: ") +
        e.what());
  }
  p->rulebase = PrepareRulebase(rulebase_json, environment, p->problems);
  if (p->rulebase) {
    try {
      if (adaptation_json.empty()) {
        p->adaptation = std::make_shared<fuzzy::Adaptation>(p->rulebase->centres());
      } else {
        auto a = std::make_shared<fuzzy::Adaptation>(
            fuzzy::ParseAdaptationJson(adaptation_json, "adaptation_json"));
        if (!(a->centres() == p->rulebase->centres())) {
          p->problems.push_back(
              "adaptation_json: its membership centres differ from the rulebase's");
        } else {
          p->adaptation = std::move(a);
        }
      }
    } catch (const std::exception& e) {
      p->problems.push_back(e.what());
    }
  }
  prepared = p;
  return p->problems;
}

std::vector<std::string> HopSpec::Check(const plant::PlantModel& /*model*/) const {
  if (!prepared) return {"spec: not prepared (HopSpec::Prepare was not called)"};
  std::vector<std::string> problems = prepared->problems;
  if (!prepared->rulebase) return problems;
  // The profile may ask only for what the rulebase covers: the span of its h_o and v_o.
  const ProfileRange range = RulebaseRange(*prepared->rulebase);
  for (std::string& p : CheckHopProfile(HopProfile{segments}, range)) problems.push_back(p);
  CheckRange(problems, "start_height_m", start_height_m, range.min_height_m, range.max_height_m,
             "m");
  return problems;
}

std::unique_ptr<SequenceController> HopSpec::MakeController() const {
  return std::make_unique<HopSequenceController>(*this);
}

double HopSpec::max_robot_time_s() const {
  // The state machine faults on any hop longer than safety.max_hop_time_s (the first hop
  // counts from the release), so no profile runs longer than this.
  const double per_hop =
      prepared ? prepared->parameters.safety.max_hop_time_s : kDefaultMaxHopTime_s;
  return per_hop * std::max(0, TotalHops(segments));
}

std::vector<ResultField> HopRecordFields(const HopRecord& r) {
  return {{"index", r.index},
          {"desired_height_m", r.desired_height_m},
          {"desired_velocity_m_s", r.desired_velocity_m_s},
          {"reference_height_m", r.reference_height_m},
          {"reference_velocity_m_s", r.reference_velocity_m_s},
          {"height_m", r.height_m},
          {"velocity_m_s", r.velocity_m_s},
          {"height_error_m", r.height_error_m},
          {"velocity_error_m_s", r.velocity_error_m_s},
          {"thrust_comm_motor_rad", r.thrust_comm_motor_rad},
          {"thrust_diff_motor_rad", r.thrust_diff_motor_rad},
          {"thigh_thrust_motor_rad", r.thigh_thrust_motor_rad},
          {"shank_thrust_motor_rad", r.shank_thrust_motor_rad},
          {"bottom_height_m", r.bottom_height_m},
          {"peak_current_a", r.peak_current_a},
          {"current_saturated", r.current_saturated},
          {"current_folded_back", r.current_folded_back},
          {"supply_limited", r.supply_limited},
          {"joint_limit_contact", r.joint_limit_contact},
          {"shank_unsafe_at_liftoff", r.shank_unsafe_at_liftoff},
          {"steady", r.steady}};
}

HopSequenceController::HopSequenceController(const HopSpec& spec) {
  const auto& p = spec.prepared;
  if (!p || !p->model || !p->rulebase || !p->adaptation) return;
  FuzzyHopSettings settings;
  settings.profile.segments = spec.segments;
  settings.start_height_m = spec.start_height_m;
  settings.adapt = spec.adapt;
  hop_ = std::make_unique<FuzzyHopController>(p->parameters, *p->model, *p->rulebase,
                                              *p->adaptation, settings);
}

plant::StartPose HopSequenceController::start_pose() const {
  if (!hop_) throw std::logic_error("the hop spec was not prepared");
  return hop_->start_pose();
}

void HopSequenceController::Start(const plant::MotorCommand& holding, double control_period_s) {
  if (!hop_) throw std::logic_error("the hop spec was not prepared");
  steps_taken_ = 0;
  hop_->Start(holding, control_period_s);
}

ControlStatus HopSequenceController::Update(const Observation& o, plant::MotorCommand* command) {
  return hop_->Update(o, command);
}

std::vector<ResultField> HopSequenceController::Result() const {
  static const std::vector<HopRecord> kNone;
  const std::vector<HopRecord>& hops = hop_ ? hop_->hops() : kNone;
  ResultRecords records;
  for (const HopRecord& r : hops) records.rows.push_back(HopRecordFields(r));
  std::string adaptation;
  if (hop_) {
    try {
      adaptation = fuzzy::AdaptationToJson(hop_->adaptation());
    } catch (const std::exception&) {
      adaptation.clear();  // a non-finite offset: never reported as if valid
    }
  }
  return {{"summary", ResultRecords{{SummaryFields(SummarizeHops(hops))}}},
          {"hops", std::move(records)},
          {"adaptation_json", std::move(adaptation)}};
}

std::vector<std::vector<ResultField>> HopSequenceController::TakeSteps() {
  std::vector<std::vector<ResultField>> steps;
  if (!hop_) return steps;
  for (; steps_taken_ < hop_->hops().size(); ++steps_taken_) {
    steps.push_back(HopRecordFields(hop_->hops()[steps_taken_]));
  }
  return steps;
}

}  // namespace kurmet::control
