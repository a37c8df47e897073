#include "clients/kurmet_sim/bench.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "control/drop.hpp"
#include "control/scripted_hop.hpp"
#include "control/simulated_run.hpp"

namespace kurmet::sim_cli {
namespace {

constexpr const char* kBaseline = "euler-0.1ms";

struct ScenarioRun {
  bool ok = true;
  std::string error;
  double simulated_s = 0;
  double tof_height_m = std::numeric_limits<double>::quiet_NaN();
  long rhs_evaluations = 0;
};

// The scenario through the one runner on the simulated robot; the TOF height is the ground
// truth's (the integrator's accuracy, not the sensors').
ScenarioRun RunScenario(const std::string& scenario, std::shared_ptr<const plant::PlantModel> model,
                        const plant::IntegratorSettings& integrator) {
  std::unique_ptr<control::SequenceSpec> spec;
  if (scenario == "drop") {
    spec = std::make_unique<control::DropSpec>();
  } else {
    spec = std::make_unique<control::ScriptedHopSpec>();
  }
  const auto controller = spec->MakeController();
  const control::SimulatedRun r = control::RunOnSimulatedRobot(model, integrator, *controller);
  ScenarioRun run;
  run.ok = r.run.end == control::RunResult::End::kCompleted;
  run.error = r.run.message;
  run.simulated_s = r.run.t_s;
  run.tof_height_m = control::FirstTofHeight(r.true_events);
  run.rhs_evaluations = r.integrator_stats.rhs_evaluations;
  return run;
}

struct Measurement {
  std::string scenario, method;
  bool ok = true;
  std::string error;
  double rtf = 0;
  double wall_s_per_run = 0;
  double tof_height_m = 0;
  double tof_error_m = 0;
  double rhs_per_tick = 0;
  bool baseline = false;
};

Measurement Measure(const std::string& scenario, const std::string& method,
                    std::shared_ptr<const plant::PlantModel> model, double reference_tof,
                    double min_seconds) {
  using Clock = std::chrono::steady_clock;
  Measurement m;
  m.scenario = scenario;
  m.method = method;
  m.baseline = method == kBaseline;
  const auto settings = plant::NamedIntegrator(method);
  // Best of repeated runs: the machine is shared and noisy, the minimum is the least
  // disturbed estimate.
  double best = std::numeric_limits<double>::infinity();
  double total = 0;
  ScenarioRun run;
  // At least two runs and min_seconds of them (a quiet moment is likelier in a longer
  // window), bounded so that a misconfigured call still ends.
  constexpr int kMaxRuns = 5000;
  for (int i = 0; i < kMaxRuns && (i < 2 || total < min_seconds); ++i) {
    const auto start = Clock::now();
    run = RunScenario(scenario, model, settings);
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    total += wall;
    best = std::min(best, wall);
    if (!run.ok) break;
  }
  m.ok = run.ok;
  m.error = run.error;
  m.wall_s_per_run = best;
  m.rtf = run.simulated_s / best;
  m.tof_height_m = run.tof_height_m;
  m.tof_error_m = std::abs(run.tof_height_m - reference_tof);
  const double ticks = run.simulated_s / model->parameters.integration.control_period_s;
  m.rhs_per_tick = static_cast<double>(run.rhs_evaluations) / ticks;
  return m;
}

}  // namespace

void AddBenchCommand(CLI::App& app, BenchOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "bench", "Real-time factor (one thread) and TOF-height error of each integrator");
  o.plant.Add(*cmd);
  o.integrators = plant::IntegratorNames();
  cmd->add_option("--integrator", o.integrators, "Integrator configurations to measure")
      ->capture_default_str();
  cmd->add_option("--scenario", o.scenarios, "Scenarios: drop, hop")->capture_default_str();
  cmd->add_option("--min-seconds", o.min_seconds,
                  "Minimum wall time spent per measurement (the best of its runs counts)")
      ->capture_default_str();
  cmd->add_flag("--json", o.json, "Machine-readable output");
}

int RunBench(const BenchOptions& o) {
  std::shared_ptr<const plant::PlantModel> model;
  try {
    model = o.plant.Load();
    for (const auto& name : o.integrators) plant::NamedIntegrator(name);
  } catch (const std::exception& e) {
    std::cerr << "kurmet-sim bench: " << e.what() << "\n";
    return clients::kExitUsage;
  }
  for (const auto& s : o.scenarios) {
    if (s != "drop" && s != "hop") {
      std::cerr << "kurmet-sim bench: --scenario " << s << ": allowed values are drop, hop\n";
      return clients::kExitUsage;
    }
  }
  std::vector<Measurement> all;
  for (const auto& scenario : o.scenarios) {
    const ScenarioRun reference = RunScenario(scenario, model, plant::NamedIntegrator("reference"));
    if (!reference.ok) {
      std::cerr << "kurmet-sim bench: reference run of " << scenario
                << " failed: " << reference.error << "\n";
      return clients::kExitError;
    }
    std::vector<std::string> methods = o.integrators;
    if (std::find(methods.begin(), methods.end(), kBaseline) == methods.end())
      methods.push_back(kBaseline);
    for (const auto& method : methods) {
      all.push_back(Measure(scenario, method, model, reference.tof_height_m, o.min_seconds));
      if (!o.json) {
        const Measurement& m = all.back();
        std::cerr << "  measured " << scenario << " / " << method << ": rtf " << m.rtf << "\n";
      }
    }
  }
  auto baseline_rtf = [&](const std::string& scenario) {
    for (const auto& m : all) {
      if (m.scenario == scenario && m.baseline) return m.rtf;
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  if (o.json) {
    nlohmann::json j;
    j["runs"] = nlohmann::json::array();
    for (const auto& m : all) {
      nlohmann::json r = {{"scenario", m.scenario},
                          {"method", m.method},
                          {"rtf", m.rtf},
                          {"baseline", m.baseline},
                          {"ratio_to_baseline", m.rtf / baseline_rtf(m.scenario)},
                          {"rhs_per_tick", m.rhs_per_tick},
                          {"ok", m.ok}};
      r["tof_height_error_m"] =
          std::isfinite(m.tof_error_m) ? nlohmann::json(m.tof_error_m) : nlohmann::json();
      r["tof_height_m"] =
          std::isfinite(m.tof_height_m) ? nlohmann::json(m.tof_height_m) : nlohmann::json();
      if (!m.ok) r["error"] = m.error;
      j["runs"].push_back(r);
    }
    std::cout << j.dump(2) << "\n";
    return clients::kExitOk;
  }
  std::cout << "scenario  method                    RTF   x baseline  RHS/tick  TOF height (m)  "
               "TOF error (mm)\n";
  for (const auto& m : all) {
    std::cout << std::left << std::setw(10) << m.scenario << std::setw(24) << m.method << std::right
              << std::fixed << std::setprecision(1) << std::setw(8) << m.rtf << std::setw(11)
              << std::setprecision(2) << m.rtf / baseline_rtf(m.scenario) << std::setw(10)
              << std::setprecision(1) << m.rhs_per_tick << std::setw(16) << std::setprecision(5)
              << m.tof_height_m << std::setw(16) << std::setprecision(4) << m.tof_error_m * 1e3
              << (m.baseline ? "  (baseline: the thesis' explicit Euler, 0.1 ms)" : "")
              << (m.ok ? "" : "  FAILED: " + m.error) << "\n";
  }
  return clients::kExitOk;
}

}  // namespace kurmet::sim_cli
