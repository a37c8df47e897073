#include "control/hopping/fuzzy_hop.hpp"

#include <algorithm>
#include <cmath>

namespace kurmet::control {
namespace {

// How many hops before this one the desired value must have been unchanged to be steady.
constexpr int kSteadyAfterHops = 3;
// A reference within this of the desired value has arrived.
constexpr double kArrived = 1e-9;

double StepToward(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

FuzzyHopPlanner::FuzzyHopPlanner(const HoppingParameters& parameters,
                                 const fuzzy::Rulebase& rulebase,
                                 const fuzzy::Adaptation& adaptation, FuzzyHopSettings settings)
    : parameters_(parameters),
      trained_(rulebase),
      adaptation_(adaptation),
      applied_(adaptation.Apply(rulebase)),
      settings_(std::move(settings)) {}

void FuzzyHopPlanner::Reset() {
  hops_.clear();
  reference_height_m_ = settings_.start_height_m;
  reference_velocity_m_s_ = 0;
}

HopThrust FuzzyHopPlanner::PlanNextHop(double height_m, double velocity_m_s) {
  const int index = static_cast<int>(hops_.size()) + 1;
  const HopSegment& desired = settings_.profile.SegmentOfHop(index);
  const ReferenceParameters& r = parameters_.reference;
  reference_height_m_ = StepToward(reference_height_m_, desired.height_m, r.max_height_step_m);
  reference_velocity_m_s_ =
      StepToward(reference_velocity_m_s_, desired.velocity_m_s, r.max_velocity_step_m_s);
  const fuzzy::FuzzyInputs inputs{height_m, velocity_m_s, reference_height_m_ - height_m,
                                  reference_velocity_m_s_ - velocity_m_s};
  next_inference_ = fuzzy::Infer(applied_, inputs);
  const fuzzy::ThrustAngles thrust = fuzzy::ToThrustAngles(next_inference_.outputs);

  next_ = HopRecord{};
  next_.index = index;
  next_.desired_height_m = desired.height_m;
  next_.desired_velocity_m_s = desired.velocity_m_s;
  next_.reference_height_m = reference_height_m_;
  next_.reference_velocity_m_s = reference_velocity_m_s_;
  next_.thrust_comm_motor_rad = next_inference_.outputs.thrust_comm_motor_rad;
  next_.thrust_diff_motor_rad = next_inference_.outputs.thrust_diff_motor_rad;
  next_.thigh_thrust_motor_rad = thrust.thigh_motor_rad;
  next_.shank_thrust_motor_rad = thrust.shank_motor_rad;
  bool steady = index > kSteadyAfterHops &&
                std::abs(reference_height_m_ - desired.height_m) < kArrived &&
                std::abs(reference_velocity_m_s_ - desired.velocity_m_s) < kArrived;
  for (int k = 1; steady && k <= kSteadyAfterHops; ++k) {
    const HopRecord& before = hops_[index - 1 - k];  // hop index - k
    steady = before.desired_height_m == desired.height_m &&
             before.desired_velocity_m_s == desired.velocity_m_s;
  }
  next_.steady = steady;
  return {thrust.thigh_motor_rad, thrust.shank_motor_rad};
}

void FuzzyHopPlanner::CompleteHop(const HopOutcome& hop) {
  HopRecord record = next_;
  record.height_m = hop.height_m;
  record.velocity_m_s = hop.velocity_m_s;
  record.height_error_m = record.reference_height_m - hop.height_m;
  record.velocity_error_m_s = record.reference_velocity_m_s - hop.velocity_m_s;
  record.bottom_height_m = hop.bottom_height_m;
  record.peak_current_a = hop.peak_current_a;
  record.current_saturated = hop.current_saturated;
  record.current_folded_back = hop.current_folded_back;
  record.supply_limited = hop.supply_limited;
  record.joint_limit_contact = hop.joint_limit_contact;
  record.shank_unsafe_at_liftoff = hop.shank_unsafe_at_liftoff;
  hops_.push_back(record);
  if (settings_.adapt) {
    // Eq. 3.5-3.8: the rules active at the last TOF, by the errors against the reference.
    const AdaptationParameters& a = parameters_.adaptation;
    const fuzzy::AdaptationGains gains{a.height_gain_rad_m, a.velocity_gain_rad_m_s, a.normalised,
                                       a.height_shared_fraction, a.velocity_shared_fraction};
    if (adaptation_.Update(next_inference_.active, record.height_error_m, record.velocity_error_m_s,
                           gains)) {
      applied_ = adaptation_.Apply(trained_);
    }
  }
}

FuzzyHopController::FuzzyHopController(const HoppingParameters& parameters,
                                       const plant::PlantModel& model,
                                       const fuzzy::Rulebase& rulebase,
                                       const fuzzy::Adaptation& adaptation,
                                       FuzzyHopSettings settings)
    : parameters_(parameters),
      machine_(parameters_.state_machine, parameters_.safety, model),
      planner_(parameters_, rulebase, adaptation, std::move(settings)) {}

plant::StartPose FuzzyHopController::start_pose() const {
  const double h = planner_.settings().start_height_m;
  const ThighShank pose = machine_.TouchdownPose(machine_.VirtualLegAngle(h, 0));
  return plant::StartPose{h, pose.thigh, pose.shank, 0.0};
}

void FuzzyHopController::Start(const plant::MotorCommand& holding, double control_period_s) {
  const double h = planner_.settings().start_height_m;
  machine_.Start(holding, control_period_s, h, 0.0);
  planner_.Reset();
  machine_.SetThrust(planner_.PlanNextHop(h, 0.0));
}

ControlStatus FuzzyHopController::Update(const Observation& o, plant::MotorCommand* command) {
  HopTick tick = machine_.Update(o, command);
  if (tick.status.state == ControlStatus::State::kFault) return tick.status;
  if (tick.completed) {
    planner_.CompleteHop(*tick.completed);
    if (planner_.done()) return ControlStatus::Done();
    machine_.SetThrust(
        planner_.PlanNextHop(tick.completed->height_m, tick.completed->velocity_m_s));
  }
  return tick.status;
}

HopRunSummary SummarizeHops(const std::vector<HopRecord>& hops) {
  HopRunSummary s;
  s.hops = static_cast<int>(hops.size());
  for (std::size_t i = 0; i < hops.size(); ++i) {
    const HopRecord& h = hops[i];
    const double eh = std::abs(h.height_error_m);
    const double ev = std::abs(h.velocity_error_m_s);
    if (!h.steady) {
      s.transition_max_height_error_m = std::max(s.transition_max_height_error_m, eh);
      s.transition_max_velocity_error_m_s = std::max(s.transition_max_velocity_error_m_s, ev);
      continue;
    }
    ++s.steady_hops;
    s.steady_max_height_error_m = std::max(s.steady_max_height_error_m, eh);
    s.steady_max_velocity_error_m_s = std::max(s.steady_max_velocity_error_m_s, ev);
    const bool same_stretch =
        i > 0 && hops[i - 1].steady && !s.steady_segments.empty() &&
        s.steady_segments.back().desired_height_m == h.desired_height_m &&
        s.steady_segments.back().desired_velocity_m_s == h.desired_velocity_m_s;
    if (!same_stretch) {
      SteadyStatistics st;
      st.desired_height_m = h.desired_height_m;
      st.desired_velocity_m_s = h.desired_velocity_m_s;
      s.steady_segments.push_back(st);
    }
    SteadyStatistics& st = s.steady_segments.back();
    // Running sums first; turned into mean and sd below.
    ++st.hops;
    st.mean_height_m += h.height_m;
    st.sd_height_m += h.height_m * h.height_m;
    st.mean_velocity_m_s += h.velocity_m_s;
    st.sd_velocity_m_s += h.velocity_m_s * h.velocity_m_s;
  }
  for (SteadyStatistics& st : s.steady_segments) {
    const double n = st.hops;
    st.mean_height_m /= n;
    st.mean_velocity_m_s /= n;
    st.sd_height_m =
        std::sqrt(std::max(0.0, st.sd_height_m / n - st.mean_height_m * st.mean_height_m));
    st.sd_velocity_m_s = std::sqrt(
        std::max(0.0, st.sd_velocity_m_s / n - st.mean_velocity_m_s * st.mean_velocity_m_s));
  }
  return s;
}

}  // namespace kurmet::control
