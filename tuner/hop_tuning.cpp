#include "tuner/hop_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <stdexcept>

#include "control/hopping/steady_hopping.hpp"
#include "tuner/evaluation_deadline.hpp"

namespace kurmet::tuner {
namespace {

using control::StateMachineParameters;

// One tuned value of Table 3.2: its key under state_machine, how it is set (both legs where
// the file has two), and its bounds. The bounds lie within what the hopping file allows
// (control/hopping/hopping_parameters.cpp), narrowed to a hop: theta_defl over the thesis'
// own drop tests (0.05-0.35 rad) and a little beyond, phase times within a stance's 0.3 s.
struct HopKnob {
  const char* name;
  std::vector<const char*> file_keys;
  double (*get)(const StateMachineParameters&);
  void (*set)(StateMachineParameters&, double);
  double lower, upper;
};

const std::vector<HopKnob>& HopKnobs() {
  static const std::vector<HopKnob> knobs = {
      {"touchdown_deflection_rad",
       {"touchdown_deflection_rad.thigh", "touchdown_deflection_rad.shank"},
       [](const StateMachineParameters& p) { return p.touchdown_deflection_rad.thigh; },
       [](StateMachineParameters& p, double v) {
         p.touchdown_deflection_rad = {v, v};
       },
       0.05,
       0.45},
      {"pre_touchdown_time_s",
       {"pre_touchdown_time_s"},
       [](const StateMachineParameters& p) { return p.pre_touchdown_time_s; },
       [](StateMachineParameters& p, double v) { p.pre_touchdown_time_s = v; },
       0.03,
       0.15},
      {"hold_time_s",
       {"hold_time_s.thigh", "hold_time_s.shank"},
       [](const StateMachineParameters& p) { return p.hold_time_s.thigh; },
       [](StateMachineParameters& p, double v) {
         p.hold_time_s = {v, v};
       },
       0.0,
       0.15},
      {"thrust_time_s",
       {"thrust_time_s"},
       [](const StateMachineParameters& p) { return p.thrust_time_s; },
       [](StateMachineParameters& p, double v) { p.thrust_time_s = v; },
       0.05,
       0.30},
      {"pre_liftoff_fraction",
       {"pre_liftoff_fraction"},
       [](const StateMachineParameters& p) { return p.pre_liftoff_fraction; },
       [](StateMachineParameters& p, double v) { p.pre_liftoff_fraction = v; },
       0.50,
       0.98},
      {"pre_liftoff_angle_rad",
       {"pre_liftoff_angle_rad"},
       [](const StateMachineParameters& p) { return p.pre_liftoff_angle_rad; },
       [](StateMachineParameters& p, double v) { p.pre_liftoff_angle_rad = v; },
       0.03,
       0.20},
      {"pre_liftoff_time_s",
       {"pre_liftoff_time_s"},
       [](const StateMachineParameters& p) { return p.pre_liftoff_time_s; },
       [](StateMachineParameters& p, double v) { p.pre_liftoff_time_s = v; },
       0.03,
       0.12},
      {"pre_tof_time_s",
       {"pre_tof_time_s"},
       [](const StateMachineParameters& p) { return p.pre_tof_time_s; },
       [](StateMachineParameters& p, double v) { p.pre_tof_time_s = v; },
       0.10,
       0.60},
  };
  return knobs;
}

double StandardDeviation(const std::vector<double>& v) {
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double sum = 0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / static_cast<double>(v.size()));
}

std::string Centimetres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", 100 * v);
  return text;
}

HopLevel Measure(double comm, const control::SteadyHoppingResult& run, const HopTuningSettings& s) {
  HopLevel level;
  level.comm_motor_rad = comm;
  if (!run.completed || static_cast<int>(run.hops.size()) < s.steady_hops) {
    level.why_unstable = "hop " + std::to_string(run.hops.size() + 1) + ": " + run.failure;
    return level;
  }
  std::vector<double> heights, velocities;
  for (auto h = run.hops.end() - s.steady_hops; h != run.hops.end(); ++h) {
    heights.push_back(h->height_m);
    velocities.push_back(h->velocity_m_s);
    level.peak_current_a = std::max(level.peak_current_a, h->peak_current_a);
    if (!level.why_unstable.empty()) continue;
    if (h->joint_limit_contact) {
      level.why_unstable = "joint-limit contact";
    } else if (h->shank_unsafe_at_liftoff) {
      level.why_unstable = "the shank unsafe at lift-off";
    } else if (h->current_folded_back) {
      level.why_unstable = "an amplifier folded back";
    }
  }
  const double n = static_cast<double>(heights.size());
  for (std::size_t i = 0; i < heights.size(); ++i) {
    level.mean_height_m += heights[i] / n;
    level.mean_velocity_m_s += velocities[i] / n;
  }
  level.height_sd_m = StandardDeviation(heights);
  level.velocity_sd_m_s = StandardDeviation(velocities);
  for (std::size_t i = 0; i < heights.size() && level.why_unstable.empty(); ++i) {
    const double dh = std::abs(heights[i] - level.mean_height_m);
    if (dh > s.steady_height_bound_m) {
      level.why_unstable = "a height " + Centimetres(dh) + " cm from the mean";
    } else if (std::abs(velocities[i]) > s.steady_velocity_bound_m_s) {
      level.why_unstable = "a velocity of " + Centimetres(velocities[i]) + " cm/s";
    }
  }
  level.stable = level.why_unstable.empty();
  return level;
}

}  // namespace

SweepSummary SummariseSweep(const std::vector<HopLevel>& levels, double reference_height_m) {
  std::size_t begin = 0, end = 0;
  for (std::size_t i = 0; i < levels.size();) {
    if (!levels[i].stable) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < levels.size() && levels[j].stable) ++j;
    if (j - i > end - begin) begin = i, end = j;
    i = j;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SweepSummary s;
  s.stable_levels = static_cast<int>(end - begin);
  s.low_m = s.high_m = s.thrust_at_reference_motor_rad = nan;
  for (std::size_t i = begin; i < end; ++i) {
    const HopLevel& l = levels[i];
    s.low_m = i == begin ? l.mean_height_m : std::min(s.low_m, l.mean_height_m);
    s.high_m = i == begin ? l.mean_height_m : std::max(s.high_m, l.mean_height_m);
    if (s.nearest < 0 || std::abs(l.mean_height_m - reference_height_m) <
                             std::abs(levels[s.nearest].mean_height_m - reference_height_m)) {
      s.nearest = static_cast<int>(i);
    }
    if (i + 1 < end && std::isnan(s.thrust_at_reference_motor_rad)) {
      const HopLevel& n = levels[i + 1];
      const double h0 = l.mean_height_m, h1 = n.mean_height_m;
      if ((h0 - reference_height_m) * (h1 - reference_height_m) <= 0 && h0 != h1) {
        s.thrust_at_reference_motor_rad =
            l.comm_motor_rad +
            (reference_height_m - h0) / (h1 - h0) * (n.comm_motor_rad - l.comm_motor_rad);
      }
    }
  }
  s.span_m = s.stable_levels == 0 ? 0.0 : s.high_m - s.low_m;
  return s;
}

const char* HopObjectiveName(HopObjective objective) {
  return objective == HopObjective::kRange ? "range" : "efficiency";
}

HopTuningProblem::HopTuningProblem(HopTuningSettings settings) : settings_(std::move(settings)) {
  const auto& levels = settings_.thrust_levels_motor_rad;
  if (levels.size() < 2) throw std::invalid_argument("thrust_levels_motor_rad: at least two");
  for (std::size_t i = 1; i < levels.size(); ++i) {
    if (!(levels[i] > levels[i - 1])) {
      throw std::invalid_argument("thrust_levels_motor_rad: must ascend");
    }
  }
  if (settings_.steady_hops < 2 || settings_.steady_hops > settings_.hops_per_level) {
    throw std::invalid_argument("steady_hops: within [2, hops_per_level]");
  }
}

std::vector<std::string> HopTuningProblem::parameter_names() const {
  std::vector<std::string> names;
  for (const HopKnob& k : HopKnobs()) names.emplace_back(k.name);
  return names;
}

std::vector<double> HopTuningProblem::lower() const {
  std::vector<double> v;
  for (const HopKnob& k : HopKnobs()) v.push_back(k.lower);
  return v;
}

std::vector<double> HopTuningProblem::upper() const {
  std::vector<double> v;
  for (const HopKnob& k : HopKnobs()) v.push_back(k.upper);
  return v;
}

std::vector<double> HopTuningProblem::start() const {
  std::vector<double> v;
  for (const HopKnob& k : HopKnobs()) {
    v.push_back(std::clamp(k.get(settings_.baseline.state_machine), k.lower, k.upper));
  }
  return v;
}

std::vector<std::string> HopTuningProblem::constraint_names() const {
  return {"reference_outside_stable_range", "stable_levels_short"};
}

std::vector<std::string> HopTuningProblem::metric_names() const {
  return {"thrust_at_reference_motor_rad",
          "stable_height_span_m",
          "stable_height_low_m",
          "stable_height_high_m",
          "stable_levels",
          "height_sd_m",
          "velocity_sd_m_s",
          "peak_current_a"};
}

control::HoppingParameters HopTuningProblem::ParametersAt(const std::vector<double>& x) const {
  control::HoppingParameters p = settings_.baseline;
  for (std::size_t i = 0; i < HopKnobs().size(); ++i) HopKnobs()[i].set(p.state_machine, x.at(i));
  return p;
}

std::vector<std::pair<std::string, double>> HopTuningProblem::FileValuesAt(
    const std::vector<double>& x) const {
  std::vector<std::pair<std::string, double>> values;
  for (std::size_t i = 0; i < HopKnobs().size(); ++i) {
    for (const char* key : HopKnobs()[i].file_keys) {
      values.emplace_back(std::string("state_machine.") + key, x.at(i));
    }
  }
  return values;
}

std::vector<HopLevel> HopTuningProblem::Sweep(const std::vector<double>& x) const {
  const control::HoppingParameters parameters = ParametersAt(x);
  control::RunHooks hooks;
  hooks.stop_requested = [] { return EvaluationDeadline::Passed(); };
  std::vector<HopLevel> levels;
  for (double comm : settings_.thrust_levels_motor_rad) {
    control::SteadyHoppingSettings hopping;
    hopping.start_height_m = settings_.reference_height_m;
    hopping.comm_motor_rad = comm;
    hopping.velocity_gain_rad_m_s = parameters.adaptation.velocity_gain_rad_m_s;
    hopping.hops = settings_.hops_per_level;
    const control::SteadyHoppingResult run = control::RunSteadyHopping(
        settings_.model, settings_.integrator, parameters, hopping, hooks);
    if (run.stopped) return {};
    levels.push_back(Measure(comm, run, settings_));
  }
  return levels;
}

Evaluation HopTuningProblem::Evaluate(const std::vector<double>& x, std::uint64_t) const {
  Evaluation e;
  try {
    const std::vector<HopLevel> levels = Sweep(x);
    if (levels.empty()) {
      e.failure = EvaluationDeadline::Failure();
      return e;
    }
    const SweepSummary sweep = SummariseSweep(levels, settings_.reference_height_m);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const HopLevel* nearest = sweep.nearest < 0 ? nullptr : &levels[sweep.nearest];
    const double thrust = sweep.thrust_at_reference_motor_rad;
    // In units of the steady height bound (a centimetre), so that a penalty weighs it as a
    // missing level; without a stable level, as far as the reference is from the ground.
    const double bound = settings_.steady_height_bound_m;
    const double outside = sweep.stable_levels == 0
                               ? settings_.reference_height_m / bound
                               : std::max(sweep.low_m - settings_.reference_height_m,
                                          settings_.reference_height_m - sweep.high_m) /
                                     bound;
    e.ok = true;
    e.constraints = {outside, 2.0 - sweep.stable_levels};
    // Infeasible points still need an objective that ranks them: the penalty's own order.
    if (settings_.objective == HopObjective::kEfficiency) {
      e.objective = std::isnan(thrust) ? settings_.thrust_levels_motor_rad.back() : thrust;
    } else {
      e.objective = -sweep.span_m;
    }
    e.metrics = {{"thrust_at_reference_motor_rad", thrust},
                 {"stable_height_span_m", sweep.span_m},
                 {"stable_height_low_m", sweep.low_m},
                 {"stable_height_high_m", sweep.high_m},
                 {"stable_levels", static_cast<double>(sweep.stable_levels)},
                 {"height_sd_m", nearest ? nearest->height_sd_m : nan},
                 {"velocity_sd_m_s", nearest ? nearest->velocity_sd_m_s : nan},
                 {"peak_current_a", nearest ? nearest->peak_current_a : nan}};
  } catch (const std::exception& ex) {
    e = Evaluation{};
    e.failure = ex.what();
  }
  return e;
}

}  // namespace kurmet::tuner
