// kurmet-sim: the plant workbench. `drop` runs the drop test of Sec. 2.5.2; `bench` measures
// the real-time factor of the integrators.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "clients/drop_pose_options.hpp"
#include "clients/kurmet_sim/bench.hpp"
#include "clients/kurmet_sim/cli_common.hpp"
#include "plant/drop_test.hpp"
#include "plant/plant_config.hpp"

namespace {

using namespace kurmet;

struct DropOptions {
  sim_cli::PlantOptions plant;
  plant::DropSettings settings;
  std::string integrator = "default";
  std::string csv_path;
  bool json = false;
};

int RunDropCommand(const DropOptions& o) {
  std::shared_ptr<const plant::PlantModel> model;
  plant::IntegratorSettings integrator;
  try {
    model = o.plant.Load();
    integrator = plant::NamedIntegrator(o.integrator);
  } catch (const std::exception& e) {
    std::cerr << "kurmet-sim drop: " << e.what() << "\n";
    return sim_cli::kExitUsage;
  }
  const auto problems = plant::CheckDropSettings(*model, o.settings);
  if (!problems.empty()) {
    std::cerr << "kurmet-sim drop: invalid arguments:\n";
    for (const auto& p : problems) std::cerr << "  " << p << "\n";
    return sim_cli::kExitUsage;
  }
  std::ofstream csv;
  if (!o.csv_path.empty()) {
    csv.open(o.csv_path);
    if (!csv) {
      std::cerr << "kurmet-sim drop: cannot write " << o.csv_path << "\n";
      return sim_cli::kExitError;
    }
    csv << std::setprecision(10);
    plant::WriteCsvHeader(csv);
  }
  const plant::DropResult r =
      plant::RunDrop(model, o.settings, integrator, [&](const plant::PlantSample& s) {
        if (csv.is_open()) plant::WriteCsvRow(csv, s);
      });
  if (!r.status.ok()) {
    std::cerr << "kurmet-sim drop: simulation failed: " << r.status.message << "\n";
    return sim_cli::kExitError;
  }
  if (o.json) {
    nlohmann::json j;
    j["events"] = nlohmann::json::array();
    for (const auto& e : r.events) {
      j["events"].push_back({{"kind", plant::EventKindName(e.kind)},
                             {"t_s", e.t_s},
                             {"torso_height_m", e.torso_height_m}});
    }
    j["settled_torso_height_m"] = r.settled_torso_height_m;
    j["integrator"] = integrator.name;
    std::cout << j.dump(2) << "\n";
    return sim_cli::kExitOk;
  }
  std::cout << std::fixed << std::setprecision(3) << "drop test: torso held at "
            << o.settings.torso_height_m << " m, thigh " << std::setprecision(1)
            << o.settings.thigh_deg << " deg, shank " << o.settings.shank_deg
            << " deg, motors holding; " << std::setprecision(3) << o.settings.duration_s
            << " s with integrator '" << integrator.name << "'\n\n";
  std::cout << "  event        t (s)   torso height (m)\n";
  for (const auto& e : r.events) {
    std::cout << "  " << std::left << std::setw(10) << plant::EventKindName(e.kind) << std::right
              << std::setw(8) << std::setprecision(4) << e.t_s << std::setw(13) << e.torso_height_m
              << "\n";
  }
  std::cout << "\nsettled torso height: " << std::setprecision(4) << r.settled_torso_height_m
            << " m\n";
  if (csv.is_open()) std::cout << "trajectory written to " << o.csv_path << "\n";
  return sim_cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kurmet-sim: the KURMET plant workbench (drop test, integrator benchmark)"};
  app.require_subcommand(1);

  DropOptions drop;
  CLI::App* drop_cmd = app.add_subcommand(
      "drop", "Drop test of Sec. 2.5.2: torso held, legs posed, released at t = 0");
  drop.plant.Add(*drop_cmd);
  clients::AddDropPoseOptions(*drop_cmd, drop.settings, "Simulated time (s)");
  drop_cmd->add_option("--integrator", drop.integrator, "Integrator configuration (see bench)")
      ->capture_default_str();
  drop_cmd->add_option("--csv", drop.csv_path,
                       "Write the trajectory (one row per ms) to this file");
  drop_cmd->add_flag("--json", drop.json, "Machine-readable output");

  sim_cli::BenchOptions bench;
  sim_cli::AddBenchCommand(app, bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : sim_cli::kExitUsage;
  }
  if (drop_cmd->parsed()) return RunDropCommand(drop);
  return sim_cli::RunBench(bench);
}
