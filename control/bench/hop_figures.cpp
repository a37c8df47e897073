// kurmet-hop-figures: the figures of fuzzy-controlled hopping (docs/CONTROL.md) on the
// simulated robot, printed as Markdown: the training of the rulebase, Table 4.2's statistics
// for Table 4.1 before and after adaptation, Table 4.3 after two adapted runs, the range of
// heights and velocities held for 30 hops, and adaptation on perturbed plants (one parameter
// at a time, the worst combination, and seeded random combinations).
//
//   kurmet-hop-figures [--section training|table-4-1|table-4-3|range|robustness]... [--threads N]
//                      [--hopping FILE --rulebase FILE] [--start-height M]
//
// --start-height moves the held start (0.58 m by default) by a fraction of a millimetre to
// hop another realisation of the same figures: the hops are deterministic, but a change that
// small moves single cells, so differences between settings are judged over several.
// The shipped hopping configuration and rulebase by default; --hopping and --rulebase hop
// another pair (configs/control/hopping-table-3-2.yaml with configs/rulebase/table-3-2.json:
// Table 3.2's machine). The training section trains for --hopping's state machine.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/hopping/rulebase_training.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/parameter_access.hpp"
#include "plant/plant_config.hpp"
#include "plant/simulated_robot.hpp"

namespace {

using namespace kurmet;
using control::FuzzyHopController;
using control::HopProfile;
using control::HopRecord;

struct Setup {
  control::HoppingParameters params;
  control::fuzzy::Rulebase rulebase{control::fuzzy::MembershipCentres{}};
  double start_height_m = control::FuzzyHopSettings{}.start_height_m;
};

std::shared_ptr<const plant::PlantModel> Model(const std::vector<std::string>& overrides = {}) {
  return std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath(), overrides));
}

struct Run {
  bool completed = false;
  std::string message;
  std::vector<HopRecord> hops;
  control::fuzzy::Adaptation adaptation{control::fuzzy::MembershipCentres{}};
};

Run HopProfileOnce(const std::shared_ptr<const plant::PlantModel>& model, const Setup& setup,
                   const HopProfile& profile, const control::fuzzy::Adaptation& adaptation,
                   bool adapt) {
  control::FuzzyHopSettings settings;
  settings.profile = profile;
  settings.adapt = adapt;
  settings.start_height_m = setup.start_height_m;
  FuzzyHopController hop(setup.params, *model, setup.rulebase, adaptation, settings);
  plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
  const control::RunResult r = control::RunController(robot, *model, hop);
  return {r.end == control::RunResult::End::kCompleted, r.message, hop.hops(), hop.adaptation()};
}

HopProfile Profile(const char* name) {
  return control::LoadHopProfile(plant::FindConfigFile(std::string("profiles/") + name), {});
}

/// Hops that lifted off with a shank motor not yet back on the safe side of the singularity.
int ShankLateHops(const std::vector<HopRecord>& hops) {
  int late = 0;
  for (const HopRecord& hop : hops) late += hop.shank_unsafe_at_liftoff ? 1 : 0;
  return late;
}

void PrintSummaryRow(const char* label, const Run& run) {
  const control::HopRunSummary s = control::SummarizeHops(run.hops);
  std::printf("| %s | %s | %d | %.1f | %.1f | %.1f | %.1f | %d |\n", label,
              run.completed ? "yes" : ("**no**: " + run.message).c_str(), s.hops,
              100 * s.steady_max_height_error_m, 100 * s.steady_max_velocity_error_m_s,
              100 * s.transition_max_height_error_m, 100 * s.transition_max_velocity_error_m_s,
              ShankLateHops(run.hops));
}

void SummaryHeader() {
  std::printf(
      "| run | completed | hops | steady max \\|e_h\\| (cm) | steady max \\|e_v\\| (cm/s) | "
      "transition max \\|e_h\\| (cm) | transition max \\|e_v\\| (cm/s) | hops with the shank "
      "late at lift-off |\n|---|---|---|---|---|---|---|---|\n");
}

void Training(const Setup& setup, int threads) {
  std::printf("## Training (Table 3.4) on %d threads\n\n", threads);
  for (bool accelerated : {false, true}) {
    control::HoppingParameters p = setup.params;
    p.training.accelerated = accelerated;
    control::TrainingSummary s;
    const control::fuzzy::Rulebase rb =
        control::TrainRulebase(Model(), plant::NamedIntegrator("default"), p,
                               control::TrainingOptions::OnThreads(threads), &s);
    const auto& centre = rb.rule(rb.Flat(rb.CentreRule()));
    std::printf(
        "- %s: %.1f s wall, %d test hops, %d of %d rules converged; rule 2422: comm %.2f, diff "
        "%.2f motor rad in %d test hops (thesis: 61.8 / 7.4)\n",
        accelerated ? "Newton steps on finite differences" : "Table 3.4's update", s.elapsed_s,
        s.test_hops, s.converged, s.rules, centre.outputs.thrust_comm_motor_rad,
        centre.outputs.thrust_diff_motor_rad, centre.training->iterations);
  }
  std::printf("\n");
}

void Table41(const Setup& setup) {
  std::printf("## Table 4.1 before and after adaptation (Table 4.2's statistics)\n\n");
  const auto model = Model();
  const HopProfile profile = Profile("table-4-1.yaml");
  control::fuzzy::Adaptation adaptation(setup.rulebase.centres());
  std::map<int, Run> runs;
  runs[0] = HopProfileOnce(model, setup, profile, adaptation, false);
  for (int k = 1; k <= 5; ++k) {
    runs[k] = HopProfileOnce(model, setup, profile, adaptation, true);
    adaptation = runs[k].adaptation;
  }
  SummaryHeader();
  for (const auto& [k, run] : runs) {
    const std::string label = k == 0 ? "no adaptation" : "adapted run " + std::to_string(k);
    PrintSummaryRow(label.c_str(), run);
  }
  std::printf(
      "\n| run | h_d (cm) | mean h (cm) | sd h (cm) | v_d (cm/s) | mean v (cm/s) | sd v (cm/s) "
      "|\n|---|---|---|---|---|---|---|\n");
  for (int k : {0, 2, 5}) {
    const control::HopRunSummary s = control::SummarizeHops(runs[k].hops);
    for (const auto& st : s.steady_segments) {
      std::printf("| %s | %.0f | %.3f | %.3f | %.0f | %.3f | %.3f |\n",
                  k == 0 ? "no adaptation" : (std::to_string(k) + (k == 2 ? "nd" : "th")).c_str(),
                  100 * st.desired_height_m, 100 * st.mean_height_m, 100 * st.sd_height_m,
                  100 * st.desired_velocity_m_s, 100 * st.mean_velocity_m_s,
                  100 * st.sd_velocity_m_s);
    }
  }
  std::printf("\n");
}

void Table43(const Setup& setup) {
  std::printf("## Table 4.3\n\n");
  const auto model = Model();
  const HopProfile profile = Profile("table-4-3.yaml");
  control::fuzzy::Adaptation adaptation(setup.rulebase.centres());
  SummaryHeader();
  PrintSummaryRow("no adaptation", HopProfileOnce(model, setup, profile, adaptation, false));
  for (int k = 1; k <= 2; ++k) {
    const Run run = HopProfileOnce(model, setup, profile, adaptation, true);
    PrintSummaryRow(("adapted run " + std::to_string(k)).c_str(), run);
    adaptation = run.adaptation;
  }
  std::printf("\n");
}

// Sec. 4.4's bounds on a run's hops.
constexpr double kSteadyHeightBound_m = 0.01;
constexpr double kSteadyVelocityBound_m_s = 0.025;
constexpr double kTransitionVelocityBound_m_s = 0.05;

/// A range cell's hops after the ramp from 0.58 m, 0 m/s and the settling.
constexpr std::size_t kRangeSettlingHops = 10;

/// The range cell's steady hops: the largest |e_h| and |e_v|, and how many lifted off with a
/// shank motor not yet back on the safe side of the singularity.
struct SteadyWindow {
  double max_height_error_m = 0;
  double max_velocity_error_m_s = 0;
  int shank_late = 0;
  bool Kept() const {
    return max_height_error_m <= kSteadyHeightBound_m &&
           max_velocity_error_m_s <= kSteadyVelocityBound_m_s && shank_late == 0;
  }
};

SteadyWindow SteadyHops(const Run& run) {
  SteadyWindow w;
  for (std::size_t i = kRangeSettlingHops; i < run.hops.size(); ++i) {
    w.max_height_error_m = std::max(w.max_height_error_m, std::abs(run.hops[i].height_error_m));
    w.max_velocity_error_m_s =
        std::max(w.max_velocity_error_m_s, std::abs(run.hops[i].velocity_error_m_s));
    w.shank_late += run.hops[i].shank_unsafe_at_liftoff ? 1 : 0;
  }
  return w;
}

/// The steady window's max |e_h| and |e_v| in cm and cm/s, then " sN" if N of its hops lifted
/// off with the shank late; "FALL@n" if the run fell at hop n.
std::string RangeCell(const Run& run) {
  if (!run.completed) return "FALL@" + std::to_string(run.hops.size() + 1);
  const SteadyWindow w = SteadyHops(run);
  char text[64];
  std::snprintf(text, sizeof text, "%.1f / %.1f", 100 * w.max_height_error_m,
                100 * w.max_velocity_error_m_s);
  if (w.shank_late > 0) return text + (" s" + std::to_string(w.shank_late));
  return text;
}

void Range(const Setup& setup) {
  const std::vector<double> velocities = {-0.6, -0.5, -0.4, -0.2, 0.0, 0.2, 0.4, 0.5, 0.6};
  const std::vector<double> heights = {0.50, 0.52, 0.54, 0.58, 0.62, 0.64, 0.66};
  const auto model = Model();
  // Each cell hops 30 hops twice with adaptation on, the second run from the first's
  // adaptation (as Table 4.3 is judged after at most two adapted runs).
  std::vector<std::vector<std::string>> cells[2];
  // The issue's cells, 0.54-0.62 m and -0.5..+0.5 m/s: within the steady bounds with every
  // lift-off safe, per run.
  int issue_cells = 0, issue_kept[2] = {0, 0};
  const auto kept = [](const Run& run) { return run.completed && SteadyHops(run).Kept(); };
  for (double h : heights) {
    cells[0].emplace_back();
    cells[1].emplace_back();
    for (double v : velocities) {
      HopProfile profile;
      profile.segments = {{30, h, v}};
      const Run first = HopProfileOnce(model, setup, profile,
                                       control::fuzzy::Adaptation(setup.rulebase.centres()), true);
      const Run second =
          first.completed ? HopProfileOnce(model, setup, profile, first.adaptation, true) : Run{};
      cells[0].back().push_back(RangeCell(first));
      cells[1].back().push_back(first.completed ? RangeCell(second) : "-");
      if (h >= 0.54 - 1e-9 && h <= 0.62 + 1e-9 && std::abs(v) <= 0.5 + 1e-9) {
        ++issue_cells;
        issue_kept[0] += kept(first) ? 1 : 0;
        issue_kept[1] += kept(second) ? 1 : 0;
      }
    }
  }
  for (int run = 0; run < 2; ++run) {
    std::printf(
        "## Range, %s: 30 hops at each height and velocity (reference ramped from 0.58 m, "
        "0 m/s), adaptation on%s\n\nCell: steady max |e_h| cm / max |e_v| cm/s over the last "
        "20 hops; sN: N of those hops lifted off with a shank motor not yet back on the safe "
        "side of the singularity; FALL if it fell.\n\n| h (m) \\ v (m/s) |",
        run == 0 ? "first run" : "second adapted run",
        run == 0 ? " from none" : " from the first run's");
    for (double v : velocities) std::printf(" %.1f |", v);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < velocities.size(); ++i) std::printf("---|");
    std::printf("\n");
    for (std::size_t i = 0; i < heights.size(); ++i) {
      std::printf("| %.2f |", heights[i]);
      for (const std::string& cell : cells[run][i]) std::printf(" %s |", cell.c_str());
      std::printf("\n");
    }
    std::printf(
        "\n%d of the issue's %d cells (0.54-0.62 m, -0.5..+0.5 m/s) keep the steady bounds with "
        "every lift-off safe.\n\n",
        issue_kept[run], issue_cells);
  }
}

struct PerturbedPlant {
  std::string label;
  std::vector<std::string> overrides;
};

/// kRandomCombinations plants, each of six parameters at its nominal value (the shipped plant
/// configuration's) or moved up or down (torso mass, spring stiffness, ground stiffness and
/// friction by 15 %, gear efficiencies and the motor constant by 10 %), each of the three
/// equally likely, drawn by std::mt19937 from seed 1, whose sequence the C++ standard fixes, so
/// the plants are the same on every machine.
std::vector<PerturbedPlant> RandomCombinations() {
  constexpr int kRandomCombinations = 16;
  struct Parameter {
    const char* name;
    double fraction;
    std::vector<const char*> keys;  // moved together
  };
  const std::vector<Parameter> parameters = {
      {"torso", 0.15, {"torso.mass_kg"}},
      {"springs", 0.15, {"usea.spring_stiffness_nm_rad"}},
      {"gears", 0.10, {"gearbox.forward_efficiency", "gearbox.backward_efficiency"}},
      {"ground", 0.15, {"ground.normal_stiffness_n_m"}},
      {"friction", 0.15, {"ground.static_friction", "ground.kinetic_friction"}},
      {"motor", 0.10, {"motor.torque_constant_nm_a"}},
  };
  plant::PlantParameters nominal = plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
  std::mt19937 random(1);
  std::vector<PerturbedPlant> plants;
  for (int n = 1; n <= kRandomCombinations; ++n) {
    PerturbedPlant plant{"random " + std::to_string(n) + ":", {}};
    for (const Parameter& p : parameters) {
      const int sign = static_cast<int>(random() % 3) - 1;
      if (sign == 0) continue;
      char text[96];
      std::snprintf(text, sizeof text, " %s %+.0f %%", p.name, 100 * sign * p.fraction);
      plant.label += text;
      for (const char* key : p.keys) {
        const double value = *plant::FindScalarParameter(nominal, key).value;
        std::snprintf(text, sizeof text, "%s=%.6g", key, value * (1 + sign * p.fraction));
        plant.overrides.emplace_back(text);
      }
    }
    if (plant.overrides.empty()) plant.label += " nominal";
    plants.push_back(plant);
  }
  return plants;
}

void Robustness(const Setup& setup) {
  std::printf(
      "## Adaptation on perturbed plants: Table 4.1, two adapted runs from the shipped "
      "rulebase\n\n");
  std::vector<PerturbedPlant> cases = {
      {"nominal", {}},
      {"torso mass +15 %", {"torso.mass_kg=13.915"}},
      {"torso mass -15 %", {"torso.mass_kg=10.285"}},
      {"spring stiffness +15 %", {"usea.spring_stiffness_nm_rad=34.5"}},
      {"spring stiffness -15 %", {"usea.spring_stiffness_nm_rad=25.5"}},
      {"gear efficiencies -10 %",
       {"gearbox.forward_efficiency=0.648", "gearbox.backward_efficiency=0.495"}},
      {"gear efficiencies +10 %",
       {"gearbox.forward_efficiency=0.792", "gearbox.backward_efficiency=0.605"}},
      {"ground stiffness +15 %", {"ground.normal_stiffness_n_m=20125"}},
      {"ground stiffness -15 %", {"ground.normal_stiffness_n_m=14875"}},
      {"friction -15 %", {"ground.static_friction=0.34", "ground.kinetic_friction=0.255"}},
      {"friction +15 %", {"ground.static_friction=0.46", "ground.kinetic_friction=0.345"}},
      {"motor constant -10 %", {"motor.torque_constant_nm_a=0.02484"}},
      {"motor constant +10 %", {"motor.torque_constant_nm_a=0.03036"}},
      {"boom damping 0.5 N m s/rad",
       {"boom.yaw_damping_nm_s_rad=0.5", "boom.pitch_damping_nm_s_rad=0.5"}},
      {"combined: torso +15 %, springs -15 %, gears -10 %, friction -15 %",
       {"torso.mass_kg=13.915", "usea.spring_stiffness_nm_rad=25.5",
        "gearbox.forward_efficiency=0.648", "gearbox.backward_efficiency=0.495",
        "ground.static_friction=0.34", "ground.kinetic_friction=0.255"}},
  };
  for (PerturbedPlant& plant : RandomCombinations()) cases.push_back(std::move(plant));
  std::printf(
      "| plant | 1st run completed | 2nd run completed | 2nd: steady max \\|e_h\\| (cm) | 2nd: "
      "steady max \\|e_v\\| (cm/s) | 2nd: transition max \\|e_v\\| (cm/s) | hops with the shank "
      "late at lift-off, both runs |\n|---|---|---|---|---|---|---|\n");
  const HopProfile profile = Profile("table-4-1.yaml");
  int kept = 0;
  for (const PerturbedPlant& c : cases) {
    const auto model = Model(c.overrides);
    const Run first = HopProfileOnce(model, setup, profile,
                                     control::fuzzy::Adaptation(setup.rulebase.centres()), true);
    const Run second = HopProfileOnce(model, setup, profile, first.adaptation, true);
    const control::HopRunSummary s = control::SummarizeHops(second.hops);
    const int shank_late = ShankLateHops(first.hops) + ShankLateHops(second.hops);
    std::printf(
        "| %s | %s | %s | %.1f | %.1f | %.1f | %d |\n", c.label.c_str(),
        first.completed ? "yes"
                        : ("**no** (hop " + std::to_string(first.hops.size() + 1) + ")").c_str(),
        second.completed ? "yes"
                         : ("**no** (hop " + std::to_string(second.hops.size() + 1) + ")").c_str(),
        100 * s.steady_max_height_error_m, 100 * s.steady_max_velocity_error_m_s,
        100 * s.transition_max_velocity_error_m_s, shank_late);
    kept += first.completed && second.completed && shank_late == 0 &&
            s.steady_max_height_error_m <= kSteadyHeightBound_m &&
            s.steady_max_velocity_error_m_s <= kSteadyVelocityBound_m_s &&
            s.transition_max_velocity_error_m_s <= kTransitionVelocityBound_m_s;
  }
  std::printf(
      "\n%d of %zu plants keep Sec. 4.4's bounds on the second run with every lift-off of both "
      "runs safe.\n\n",
      kept, cases.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections;
  int threads = 2;
  std::filesystem::path hopping_file = control::DefaultHoppingConfigPath();
  std::filesystem::path rulebase_file = plant::FindConfigFile(control::kShippedRulebaseFile);
  double start_height_m = control::FuzzyHopSettings{}.start_height_m;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--section") == 0 && i + 1 < argc) {
      sections.emplace_back(argv[++i]);
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--hopping") == 0 && i + 1 < argc) {
      hopping_file = argv[++i];
    } else if (std::strcmp(argv[i], "--rulebase") == 0 && i + 1 < argc) {
      rulebase_file = argv[++i];
    } else if (std::strcmp(argv[i], "--start-height") == 0 && i + 1 < argc) {
      char* end = nullptr;
      start_height_m = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0') start_height_m = NAN;
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-hop-figures [--section NAME]... [--threads N] [--hopping FILE "
                   "--rulebase FILE] [--start-height M]\n");
      return 2;
    }
  }
  if (sections.empty()) sections = {"training", "table-4-1", "table-4-3", "range", "robustness"};
  Setup setup;
  setup.params = control::LoadHoppingParameters(hopping_file);
  setup.rulebase = control::fuzzy::ReadRulebaseFile(rulebase_file);
  const control::ProfileRange range = control::RulebaseRange(setup.rulebase);
  if (!(start_height_m >= range.min_height_m && start_height_m <= range.max_height_m)) {
    std::fprintf(stderr, "--start-height: %g m is not in the rulebase's h_o span %g..%g m\n",
                 start_height_m, range.min_height_m, range.max_height_m);
    return 2;
  }
  setup.start_height_m = start_height_m;
  for (const std::string& s : sections) {
    const auto start = std::chrono::steady_clock::now();
    if (s == "training")
      Training(setup, threads);
    else if (s == "table-4-1")
      Table41(setup);
    else if (s == "table-4-3")
      Table43(setup);
    else if (s == "range")
      Range(setup);
    else if (s == "robustness")
      Robustness(setup);
    else {
      std::fprintf(stderr, "unknown section %s\n", s.c_str());
      return 2;
    }
    std::fprintf(stderr, "%s: %.1f s\n", s.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::fflush(stdout);
  }
  return 0;
}
