#include "control/jump_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include "control/hop_sequence.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::control {
namespace {

constexpr double kNotMade = std::numeric_limits<double>::quiet_NaN();
// Before Prepare has loaded the hopping configuration, the shipped per-hop bound.
constexpr double kDefaultMaxHopTime_s = HopSafetyParameters{}.max_hop_time_s;
constexpr int kMaxHopsAround = 100;  // fuzzy hops before or after the jumps
constexpr char kNotRunnable[] =
    "the jump spec was not prepared, or Check found problems in it: nothing to run";

std::vector<std::string> LaunchWords() {
  return {JumpLaunchName(JumpLaunch::kDrop), JumpLaunchName(JumpLaunch::kGround),
          JumpLaunchName(JumpLaunch::kHopping)};
}

bool IsJump(JumpRole role) {
  return role == JumpRole::kPrimary || role == JumpRole::kRecovery;
}

}  // namespace

std::vector<SpecField> JumpSpec::Fields() {
  return {
      {"launch", SpecChoice{&launch, LaunchWords()}, "from",
       "Launch: drop (held at the launch height), ground (standing, a crouching jump first) or "
       "hopping (fuzzy hopping to the launch height first)"},
      {"primary", &primary, "primary", "Make the primary jump (Table 5.1)"},
      {"recovery", &recovery, "recovery", "Make the recovery jump (after the primary one if both)"},
      {"params_yaml", &params_yaml, "params",
       "Jump parameters (YAML in the format of configs/jump/table-5-1.yaml, the default)"},
      {"rulebase_json", &rulebase_json, "rulebase",
       "Rulebase JSON file of the hopping launch (default: the server's shipped one)"},
      {"hops_before", &hops_before, "hops-before",
       "Hopping launch: fuzzy hops toward the launch height before the jumps"},
      {"hops_after", &hops_after, "hops-after",
       "Hopping launch: fuzzy hops after the recovery jump"},
      {"hopping_height_m", &hopping_height_m, "hopping-height",
       "Hopping launch: the held start's and the hops after the recovery's TOF height (m)"},
  };
}

HighJumpSettings JumpSpec::Settings() const {
  HighJumpSettings s;
  s.launch = ParseJumpLaunch(launch).value_or(JumpLaunch::kDrop);
  s.primary = primary;
  s.recovery = recovery;
  s.hops_before = hops_before;
  s.hops_after = hops_after;
  s.hopping_height_m = hopping_height_m;
  return s;
}

std::vector<std::string> JumpSpec::Prepare(const SequenceEnvironment& environment) {
  auto p = std::make_shared<Prepared>();
  p->model = environment.model;
  try {
    p->hopping = LoadHoppingParameters(DefaultHoppingConfigPath(environment.config_dir));
  } catch (const std::exception& e) {
    p->problems.push_back(std::string("hopping configuration: ") + e.what());
  }
  try {
    p->jump = params_yaml.empty()
                  ? LoadJumpParameters(DefaultJumpParametersPath(environment.config_dir))
                  : ParseJumpParameters(params_yaml, "params_yaml");
  } catch (const plant::ConfigError& e) {
    // Each problem on its own, named "params_yaml: key: ..." (or by the shipped file's path).
    for (const std::string& problem : e.problems()) {
      p->problems.push_back(params_yaml.empty() ? "params_yaml: empty, and the shipped jump "
                                                  "parameters are invalid: " +
                                                      problem
                                                : problem);
    }
  } catch (const std::exception& e) {
    p->problems.push_back(params_yaml.empty()
                              ? std::string("params_yaml: empty, and the shipped jump "
                                            "parameters cannot be read: ") +
                                    e.what()
                              : std::string(e.what()));
  }
  if (launch == JumpLaunchName(JumpLaunch::kHopping)) {
    p->rulebase = PrepareRulebase(rulebase_json, environment, p->problems);
    if (p->rulebase) p->adaptation = std::make_shared<fuzzy::Adaptation>(p->rulebase->centres());
  }
  prepared = p;
  return p->problems;
}

std::vector<std::string> JumpSpec::Check(const plant::PlantModel& /*model*/) const {
  if (!prepared) return {"spec: not prepared (JumpSpec::Prepare was not called)"};
  std::vector<std::string> problems = prepared->problems;
  CheckChoice(problems, "launch", launch, LaunchWords());
  if (!primary && !recovery) {
    problems.push_back(
        "primary: false, and recovery too: a jump sequence makes the primary jump, the "
        "recovery jump or both");
  }
  CheckRange(problems, "hops_before", hops_before, 1, kMaxHopsAround, "hops");
  CheckRange(problems, "hops_after", hops_after, 0, kMaxHopsAround, "hops");
  if (launch == JumpLaunchName(JumpLaunch::kHopping) && prepared->rulebase) {
    // Fuzzy hopping may aim only at what the rulebase covers: the launch height too.
    const ProfileRange range = RulebaseRange(*prepared->rulebase);
    CheckRange(problems, "hopping_height_m", hopping_height_m, range.min_height_m,
               range.max_height_m, "m");
    if (prepared->problems.empty()) {
      CheckRange(problems, "params_yaml: launch_height_m", prepared->jump.launch_height_m,
                 range.min_height_m, range.max_height_m, "m (the hopping launch's rulebase)");
    }
  }
  return problems;
}

std::unique_ptr<SequenceController> JumpSpec::MakeController() const {
  return std::make_unique<JumpSequenceController>(*this);
}

double JumpSpec::max_robot_time_s() const {
  const double per_hop = prepared ? prepared->hopping.safety.max_hop_time_s : kDefaultMaxHopTime_s;
  HighJumpSettings s = Settings();
  s.hops_before = std::clamp(s.hops_before, 0, kMaxHopsAround);
  s.hops_after = std::clamp(s.hops_after, 0, kMaxHopsAround);
  return per_hop * static_cast<double>(JumpPlan(s).size());
}

std::vector<ResultField> JumpStepFields(int index, const JumpRecord& r) {
  return {{"index", index},
          {"role", std::string(JumpRoleName(r.role))},
          {"height_m", r.hop.height_m},
          {"velocity_m_s", r.hop.velocity_m_s},
          {"bottom_height_m", r.hop.bottom_height_m},
          {"thigh_thrust_motor_rad", r.hop.thrust.thigh_motor_rad},
          {"shank_thrust_motor_rad", r.hop.thrust.shank_motor_rad},
          {"peak_current_a", r.hop.peak_current_a},
          {"current_saturated", r.hop.current_saturated},
          {"current_folded_back", r.hop.current_folded_back},
          {"supply_limited", r.hop.supply_limited},
          {"joint_limit_contact", r.hop.joint_limit_contact},
          {"shank_unsafe_at_liftoff", r.hop.shank_unsafe_at_liftoff},
          {"hip_margin_at_bottom_rad", r.at_bottom.hip_rad},
          {"knee_margin_at_bottom_rad", r.at_bottom.knee_rad},
          {"smallest_hip_margin_rad", r.smallest.hip_rad},
          {"smallest_knee_margin_rad", r.smallest.knee_rad}};
}

JumpSequenceController::JumpSequenceController(const JumpSpec& spec) {
  const auto& p = spec.prepared;
  if (!p || !p->model || !p->problems.empty() || !ParseJumpLaunch(spec.launch)) return;
  const HighJumpSettings settings = spec.Settings();
  if (JumpPlan(settings).empty()) return;
  jump_ = std::make_unique<HighJumpController>(p->hopping, p->jump, *p->model, settings,
                                               p->rulebase.get(), p->adaptation.get());
}

plant::StartPose JumpSequenceController::start_pose() const {
  if (!jump_) throw std::logic_error(kNotRunnable);
  return jump_->start_pose();
}

void JumpSequenceController::Start(const plant::MotorCommand& holding, double control_period_s) {
  if (!jump_) throw std::logic_error(kNotRunnable);
  steps_taken_ = 0;
  held_height_m_ = jump_->start_pose().torso_height_m;
  jump_->Start(holding, control_period_s);
}

ControlStatus JumpSequenceController::Update(const Observation& o, plant::MotorCommand* command) {
  if (!jump_) return ControlStatus::Fault(kNotRunnable);
  return jump_->Update(o, command);
}

std::vector<ResultField> JumpSequenceController::Result() const {
  static const std::vector<JumpRecord> kNone;
  const std::vector<JumpRecord>& records = jump_ ? jump_->records() : kNone;
  double primary = kNotMade, recovery = kNotMade;
  double launch_height = kNotMade, launch_velocity = kNotMade;
  double peak_current = kNotMade, hip = kNotMade, knee = kNotMade;
  bool saturated = false, folded_back = false, supply = false, contact = false;
  bool shank_unsafe = false;
  // The summary over the jumps: those made, and one a fault cut short (its margins and flags
  // so far: often the reason for the fault).
  const auto summarise = [&](const JumpRecord& r) {
    peak_current = std::isnan(peak_current) ? r.hop.peak_current_a
                                            : std::max(peak_current, r.hop.peak_current_a);
    hip = std::isnan(hip) ? r.smallest.hip_rad : std::min(hip, r.smallest.hip_rad);
    knee = std::isnan(knee) ? r.smallest.knee_rad : std::min(knee, r.smallest.knee_rad);
    saturated = saturated || r.hop.current_saturated;
    folded_back = folded_back || r.hop.current_folded_back;
    supply = supply || r.hop.supply_limited;
    contact = contact || r.hop.joint_limit_contact;
    shank_unsafe = shank_unsafe || r.hop.shank_unsafe_at_liftoff;
  };
  // The TOF the first jump started from: the hop before it, or the held start.
  const auto launched_from = [&](std::size_t i) {
    if (!std::isnan(launch_height)) return;
    launch_height = i > 0 ? records[i - 1].hop.height_m : held_height_m_;
    launch_velocity = i > 0 ? records[i - 1].hop.velocity_m_s : 0.0;
  };
  ResultRecords steps;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const JumpRecord& r = records[i];
    steps.rows.push_back(JumpStepFields(static_cast<int>(i) + 1, r));
    if (!IsJump(r.role)) continue;
    launched_from(i);
    (r.role == JumpRole::kPrimary ? primary : recovery) = r.hop.height_m;
    summarise(r);
  }
  if (const std::optional<JumpRecord> cut = jump_ ? jump_->under_way() : std::nullopt;
      cut && IsJump(cut->role) && std::isfinite(cut->smallest.knee_rad)) {
    launched_from(records.size());
    summarise(*cut);
  }
  return {{"primary_height_m", primary},        {"recovery_tof_height_m", recovery},
          {"launch_height_m", launch_height},   {"launch_velocity_m_s", launch_velocity},
          {"peak_current_a", peak_current},     {"smallest_hip_margin_rad", hip},
          {"smallest_knee_margin_rad", knee},   {"current_saturated", saturated},
          {"current_folded_back", folded_back}, {"supply_limited", supply},
          {"joint_limit_contact", contact},     {"shank_unsafe_at_liftoff", shank_unsafe},
          {"steps", std::move(steps)}};
}

std::vector<std::vector<ResultField>> JumpSequenceController::TakeSteps() {
  std::vector<std::vector<ResultField>> steps;
  if (!jump_) return steps;
  for (; steps_taken_ < jump_->records().size(); ++steps_taken_) {
    steps.push_back(
        JumpStepFields(static_cast<int>(steps_taken_) + 1, jump_->records()[steps_taken_]));
  }
  return steps;
}

}  // namespace kurmet::control
