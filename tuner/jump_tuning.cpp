#include "tuner/jump_tuning.hpp"

#include <algorithm>
#include <exception>
#include <functional>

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

constexpr const char* kPhases[] = {"primary", "recovery"};

JumpPhaseParameters& Phase(JumpParameters& j, int phase) {
  return phase == 0 ? j.primary : j.recovery;
}

}  // namespace

JumpTuningProblem::JumpTuningProblem(JumpTuningSettings settings)
    : settings_(std::move(settings)) {}

std::vector<std::string> JumpTuningProblem::parameter_names() const {
  std::vector<std::string> names;
  for (const char* phase : kPhases) {
    for (const Knob& k : Knobs()) names.push_back(std::string(phase) + "." + k.name);
  }
  return names;
}

std::vector<double> JumpTuningProblem::lower() const {
  std::vector<double> v;
  for (int phase = 0; phase < 2; ++phase) {
    for (const Knob& k : Knobs()) v.push_back(k.lower);
  }
  return v;
}

std::vector<double> JumpTuningProblem::upper() const {
  std::vector<double> v;
  for (int phase = 0; phase < 2; ++phase) {
    for (const Knob& k : Knobs()) v.push_back(k.upper);
  }
  return v;
}

std::vector<double> JumpTuningProblem::start() const {
  JumpParameters j = settings_.baseline;
  std::vector<double> v;
  for (int phase = 0; phase < 2; ++phase) {
    for (const Knob& k : Knobs()) v.push_back(k.value(Phase(j, phase)));
  }
  return v;
}

std::vector<std::string> JumpTuningProblem::constraint_names() const {
  return {"joint_margin_rad",    "joint_limit_contact",        "shank_unsafe_at_liftoff",
          "current_folded_back", "recovery_tof_below_range_m", "recovery_tof_above_range_m"};
}

std::vector<std::string> JumpTuningProblem::metric_names() const {
  return {"primary_height_m", "recovery_tof_height_m", "peak_current_a",
          "smallest_joint_margin_rad"};
}

JumpParameters JumpTuningProblem::ParametersAt(const std::vector<double>& x) const {
  JumpParameters j = settings_.baseline;
  std::size_t i = 0;
  for (int phase = 0; phase < 2; ++phase) {
    for (const Knob& k : Knobs()) k.value(Phase(j, phase)) = x.at(i++);
  }
  return j;
}

Evaluation JumpTuningProblem::Evaluate(const std::vector<double>& x, std::uint64_t) const {
  Evaluation e;
  try {
    control::HighJumpSettings jump;
    jump.launch = control::JumpLaunch::kDrop;
    jump.primary = jump.recovery = true;
    control::HighJumpController controller(settings_.hopping, ParametersAt(x), *settings_.model,
                                           jump);
    plant::SimulatedRobot robot(settings_.model, settings_.integrator);
    control::RunHooks hooks;
    hooks.stop_requested = [] { return EvaluationDeadline::Passed(); };
    const control::RunResult run =
        control::RunController(robot, *settings_.model, controller, hooks);
    if (run.end == control::RunResult::End::kStopped) {
      e.failure = EvaluationDeadline::Failure();
      return e;
    }
    if (run.end != control::RunResult::End::kCompleted || controller.records().size() != 2) {
      e.failure = std::string(control::RunEndName(run.end)) + ": " + run.message;
      return e;
    }
    const control::JumpRecord& p = controller.records()[0];
    const control::JumpRecord& r = controller.records()[1];
    const double margin = std::min(
        {p.smallest.hip_rad, p.smallest.knee_rad, r.smallest.hip_rad, r.smallest.knee_rad});
    const auto flag = [](bool set) { return set ? 1.0 : -1.0; };
    e.ok = true;
    e.objective = -p.hop.height_m;
    e.constraints = {
        settings_.hopping.safety.joint_limit_margin_rad - margin,
        // Both legs (the margins are the left leg's): the state machine's own flag.
        flag(p.hop.joint_limit_contact || r.hop.joint_limit_contact),
        flag(p.hop.shank_unsafe_at_liftoff || r.hop.shank_unsafe_at_liftoff),
        flag(p.hop.current_folded_back || r.hop.current_folded_back),
        settings_.min_recovery_tof_m - r.hop.height_m,
        r.hop.height_m - settings_.max_recovery_tof_m,
    };
    e.metrics = {{"primary_height_m", p.hop.height_m},
                 {"recovery_tof_height_m", r.hop.height_m},
                 {"peak_current_a", std::max(p.hop.peak_current_a, r.hop.peak_current_a)},
                 {"smallest_joint_margin_rad", margin}};
  } catch (const std::exception& ex) {
    e = Evaluation{};
    e.failure = ex.what();
  }
  return e;
}

}  // namespace kurmet::tuner
