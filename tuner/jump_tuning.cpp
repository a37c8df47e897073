#include "tuner/jump_tuning.hpp"

#include <algorithm>
#include <exception>
#include <functional>
#include <stdexcept>

#include "control/jump/high_jump.hpp"
#include "control/runner.hpp"
#include "tuner/evaluation_deadline.hpp"

namespace kurmet::tuner {
namespace {

using control::JumpParameters;
using control::JumpPhaseParameters;

// One tuned value: its name, where it lives in a phase, and its bounds.
struct Knob {
  const char* name;
  double& (*value)(JumpPhaseParameters&);
  double lower, upper;
};

// Within what the jump file allows (control/jump/jump_parameters.cpp), narrowed to what a
// jump can use: a hold or thrust beyond 0.2-0.3 s outlasts the stance.
const std::vector<Knob>& Knobs() {
  static const std::vector<Knob> knobs = {
      {"touchdown_deflection_rad.thigh",
       [](JumpPhaseParameters& p) -> double& { return p.touchdown_deflection_rad.thigh; }, 0.05,
       0.60},
      {"touchdown_deflection_rad.shank",
       [](JumpPhaseParameters& p) -> double& { return p.touchdown_deflection_rad.shank; }, 0.05,
       0.60},
      {"hold_time_s.thigh", [](JumpPhaseParameters& p) -> double& { return p.hold_time_s.thigh; },
       0.0, 0.20},
      {"hold_time_s.shank", [](JumpPhaseParameters& p) -> double& { return p.hold_time_s.shank; },
       0.0, 0.20},
      {"thrust_time_s", [](JumpPhaseParameters& p) -> double& { return p.thrust_time_s; }, 0.03,
       0.30},
      {"pre_liftoff_time_s", [](JumpPhaseParameters& p) -> double& { return p.pre_liftoff_time_s; },
       0.03, 0.15},
      {"thrust_comm_motor_rad",
       [](JumpPhaseParameters& p) -> double& { return p.thrust_comm_motor_rad; }, 0.0, 200.0},
      {"thrust_diff_motor_rad",
       [](JumpPhaseParameters& p) -> double& { return p.thrust_diff_motor_rad; }, -30.0, 30.0},
  };
  return knobs;
}

// The phases tuned, in the parameters' order: the crouch's last, with the ground launch.
struct TunedPhase {
  const char* name;
  JumpPhaseParameters JumpParameters::*phase;
};

std::vector<TunedPhase> TunedPhases(const std::vector<control::JumpLaunch>& launches) {
  std::vector<TunedPhase> phases = {{"primary", &JumpParameters::primary},
                                    {"recovery", &JumpParameters::recovery}};
  if (std::find(launches.begin(), launches.end(), control::JumpLaunch::kGround) != launches.end()) {
    phases.push_back({"crouch", &JumpParameters::crouch});
  }
  return phases;
}

// One launch's jumps as the constraints and metrics need them.
struct LaunchOutcome {
  const control::JumpRecord* primary = nullptr;
  const control::JumpRecord* recovery = nullptr;
};

}  // namespace

JumpTuningProblem::JumpTuningProblem(JumpTuningSettings settings) : settings_(std::move(settings)) {
  const auto& l = settings_.launches;
  if (l.empty()) throw std::invalid_argument("launches: at least one (drop, ground, hopping)");
  for (std::size_t i = 0; i < l.size(); ++i) {
    if (std::find(l.begin() + static_cast<std::ptrdiff_t>(i) + 1, l.end(), l[i]) != l.end()) {
      throw std::invalid_argument(std::string("launches: ") + control::JumpLaunchName(l[i]) +
                                  " is named twice");
    }
  }
  if (std::find(l.begin(), l.end(), control::JumpLaunch::kHopping) != l.end() &&
      (!settings_.rulebase || !settings_.adaptation)) {
    throw std::invalid_argument("launches: the hopping launch needs a rulebase and adaptation");
  }
}

std::vector<std::string> JumpTuningProblem::parameter_names() const {
  std::vector<std::string> names;
  for (const TunedPhase& phase : TunedPhases(settings_.launches)) {
    for (const Knob& k : Knobs()) names.push_back(std::string(phase.name) + "." + k.name);
  }
  return names;
}

std::vector<double> JumpTuningProblem::lower() const {
  std::vector<double> v;
  for (std::size_t p = 0; p < TunedPhases(settings_.launches).size(); ++p) {
    for (const Knob& k : Knobs()) v.push_back(k.lower);
  }
  return v;
}

std::vector<double> JumpTuningProblem::upper() const {
  std::vector<double> v;
  for (std::size_t p = 0; p < TunedPhases(settings_.launches).size(); ++p) {
    for (const Knob& k : Knobs()) v.push_back(k.upper);
  }
  return v;
}

std::vector<double> JumpTuningProblem::start() const {
  JumpParameters j = settings_.baseline;
  std::vector<double> v;
  for (const TunedPhase& phase : TunedPhases(settings_.launches)) {
    for (const Knob& k : Knobs()) v.push_back(k.value(j.*phase.phase));
  }
  return v;
}

std::vector<std::string> JumpTuningProblem::constraint_names() const {
  return {"joint_margin_rad",    "joint_limit_contact",        "shank_unsafe_at_liftoff",
          "current_folded_back", "recovery_tof_below_range_m", "recovery_tof_above_range_m"};
}

std::vector<std::string> JumpTuningProblem::metric_names() const {
  std::vector<std::string> names = {"primary_height_m", "recovery_tof_height_m", "peak_current_a",
                                    "smallest_joint_margin_rad"};
  if (settings_.launches.size() > 1) {
    for (control::JumpLaunch l : settings_.launches) {
      names.push_back(std::string("primary_height_m.") + control::JumpLaunchName(l));
      names.push_back(std::string("recovery_tof_height_m.") + control::JumpLaunchName(l));
    }
  }
  return names;
}

JumpParameters JumpTuningProblem::ParametersAt(const std::vector<double>& x) const {
  JumpParameters j = settings_.baseline;
  std::size_t i = 0;
  for (const TunedPhase& phase : TunedPhases(settings_.launches)) {
    for (const Knob& k : Knobs()) k.value(j.*phase.phase) = x.at(i++);
  }
  return j;
}

Evaluation JumpTuningProblem::Evaluate(const std::vector<double>& x, std::uint64_t) const {
  Evaluation e;
  try {
    const JumpParameters parameters = ParametersAt(x);
    const auto flag = [](bool set) { return set ? 1.0 : -1.0; };
    const bool several = settings_.launches.size() > 1;
    std::vector<std::pair<std::string, double>> per_launch;
    double lowest_primary = 0, its_recovery = 0, peak_current = 0, margin = 0;
    std::vector<double> worst;
    for (std::size_t n = 0; n < settings_.launches.size(); ++n) {
      const control::JumpLaunch launch = settings_.launches[n];
      const std::string name = control::JumpLaunchName(launch);
      control::HighJumpSettings jump;
      jump.launch = launch;
      jump.primary = jump.recovery = true;
      control::HighJumpController controller(settings_.hopping, parameters, *settings_.model, jump,
                                             settings_.rulebase.get(), settings_.adaptation.get());
      plant::SimulatedRobot robot(settings_.model, settings_.integrator);
      control::RunHooks hooks;
      hooks.stop_requested = [] { return EvaluationDeadline::Passed(); };
      const control::RunResult run =
          control::RunController(robot, *settings_.model, controller, hooks);
      if (run.end == control::RunResult::End::kStopped) {
        e.failure = EvaluationDeadline::Failure();
        return e;
      }
      LaunchOutcome o;
      for (const control::JumpRecord& r : controller.records()) {
        if (r.role == control::JumpRole::kPrimary) o.primary = &r;
        if (r.role == control::JumpRole::kRecovery) o.recovery = &r;
      }
      if (run.end != control::RunResult::End::kCompleted || !o.primary || !o.recovery) {
        e.failure = (several ? name + " launch: " : std::string()) + control::RunEndName(run.end) +
                    ": " + run.message;
        return e;
      }
      const control::JumpRecord& p = *o.primary;
      const control::JumpRecord& r = *o.recovery;
      const double launch_margin = std::min(
          {p.smallest.hip_rad, p.smallest.knee_rad, r.smallest.hip_rad, r.smallest.knee_rad});
      const std::vector<double> constraints = {
          settings_.hopping.safety.joint_limit_margin_rad - launch_margin,
          // Both legs (the margins are the left leg's): the state machine's own flag.
          flag(p.hop.joint_limit_contact || r.hop.joint_limit_contact),
          flag(p.hop.shank_unsafe_at_liftoff || r.hop.shank_unsafe_at_liftoff),
          flag(p.hop.current_folded_back || r.hop.current_folded_back),
          settings_.min_recovery_tof_m - r.hop.height_m,
          r.hop.height_m - settings_.max_recovery_tof_m,
      };
      const double current = std::max(p.hop.peak_current_a, r.hop.peak_current_a);
      if (n == 0 || p.hop.height_m < lowest_primary) {
        lowest_primary = p.hop.height_m;
        its_recovery = r.hop.height_m;
      }
      peak_current = n == 0 ? current : std::max(peak_current, current);
      margin = n == 0 ? launch_margin : std::min(margin, launch_margin);
      if (n == 0) worst = constraints;
      for (std::size_t k = 0; k < worst.size(); ++k) worst[k] = std::max(worst[k], constraints[k]);
      if (several) {
        per_launch.emplace_back("primary_height_m." + name, p.hop.height_m);
        per_launch.emplace_back("recovery_tof_height_m." + name, r.hop.height_m);
      }
    }
    e.ok = true;
    e.objective = -lowest_primary;
    e.constraints = worst;
    e.metrics = {{"primary_height_m", lowest_primary},
                 {"recovery_tof_height_m", its_recovery},
                 {"peak_current_a", peak_current},
                 {"smallest_joint_margin_rad", margin}};
    e.metrics.insert(e.metrics.end(), per_launch.begin(), per_launch.end());
  } catch (const std::exception& ex) {
    e = Evaluation{};
    e.failure = ex.what();
  }
  return e;
}

}  // namespace kurmet::tuner
