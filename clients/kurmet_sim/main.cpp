// kurmet-sim: the plant workbench. One command per sequence kind (the drop test of
// Sec. 2.5.2, the scripted hop, ...) runs it on the simulated robot through the one runner;
// `bench` measures the real-time factor of the integrators.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "clients/common/hop_files.hpp"
#include "clients/common/jump_plot.hpp"
#include "clients/common/plant_options.hpp"
#include "clients/common/rulebase_train.hpp"
#include "clients/common/sequence_options.hpp"
#include "clients/common/sequence_output.hpp"
#include "clients/kurmet_sim/bench.hpp"
#include "control/simulated_run.hpp"
#include "server/sequence_proto.hpp"

namespace {

using namespace kurmet;

struct RunOptions {
  clients::PlantOptions plant;
  std::string integrator = "default";
  std::string csv_path;
  bool json = false;
  bool truth = false;
  clients::HopFiles hop;       // the hop command only
  std::string jump_plot_path;  // the jump command only
};

int RunSequenceCommand(clients::SequenceCommand& c, const RunOptions& o) {
  const std::string name = std::string("kurmet-sim ") + c.kind->command;
  std::shared_ptr<const plant::PlantModel> model;
  plant::IntegratorSettings integrator;
  try {
    model = o.plant.Load();
    integrator = plant::NamedIntegrator(o.integrator);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return clients::kExitUsage;
  }
  std::optional<std::string> file_error = clients::ReadFileOptions(c);
  if (!file_error && clients::IsHopCommand(c)) file_error = clients::LoadHopFiles(o.hop, c);
  if (file_error) {
    std::cerr << name << ": " << *file_error << "\n";
    return clients::kExitUsage;
  }
  c.spec->Prepare({model.get(), o.plant.config_dir});
  if (const auto problems = c.spec->Check(*model); !problems.empty()) {
    std::cerr << name << ": invalid arguments:\n";
    for (const auto& p : problems) std::cerr << "  " << p << "\n";
    return clients::kExitUsage;
  }
  std::ofstream csv;
  if (!o.csv_path.empty()) {
    csv.open(o.csv_path);
    if (!csv) {
      std::cerr << name << ": cannot write " << o.csv_path << "\n";
      return clients::kExitError;
    }
    csv << std::setprecision(10);
    plant::WriteCsvHeader(csv);
  }
  const auto controller = c.spec->MakeController();
  std::vector<plant::PlantSample> plotted;  // jump --plot
  const control::SimulatedRun r = control::RunOnSimulatedRobot(model, integrator, *controller,
                                                               [&](const plant::PlantSample& s) {
                                                                 if (csv.is_open())
                                                                   plant::WriteCsvRow(csv, s);
                                                                 if (!o.jump_plot_path.empty())
                                                                   plotted.push_back(s);
                                                               });
  // A controller fault (a fall) still reports what was reached, as the server does.
  const bool completed = r.run.end == control::RunResult::End::kCompleted;
  if (!completed && r.run.end != control::RunResult::End::kControllerFault) {
    std::cerr << name << ": " << control::RunEndName(r.run.end) << ": " << r.run.message << "\n";
    return clients::kExitError;
  }
  clients::SequenceReport report;
  report.kind = c.kind->name;
  server::SpecToProto(*c.kind, *c.spec, &report.spec);
  report.result = server::ResultToProto(*c.kind, r.run, *controller, integrator.name);
  std::vector<std::string> notes;
  if (clients::IsHopCommand(c)) file_error = clients::SaveHopFiles(o.hop, c, report.result, &notes);
  if (!o.jump_plot_path.empty()) {
    file_error = clients::SaveJumpPlot(o.jump_plot_path, plotted, report.result, &notes);
  }
  if (o.truth) {
    report.has_true_events = true;
    for (const control::HopEvent& e : r.true_events)
      report.true_events.push_back(server::ToProto(e));
  }
  if (o.json) {
    std::cout << clients::SequenceJson(report) << "\n";
  } else {
    clients::PrintSequenceTable(std::cout, report);
    if (csv.is_open()) std::cout << "trajectory written to " << o.csv_path << "\n";
    for (const std::string& note : notes) std::cout << note << "\n";
  }
  if (!completed) {
    std::cerr << name << ": " << control::RunEndName(r.run.end) << ": " << r.run.message << "\n";
  }
  if (file_error) std::cerr << name << ": " << *file_error << "\n";
  return completed && !file_error ? clients::kExitOk : clients::kExitError;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kurmet-sim: the KURMET plant workbench (motion sequences, integrator benchmark)"};
  app.require_subcommand(1);

  std::vector<clients::SequenceCommand> sequences = clients::AddSequenceCommands(app);
  std::vector<RunOptions> options(sequences.size());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    CLI::App& cmd = *sequences[i].command;
    options[i].plant.Add(cmd);
    cmd.add_option("--integrator", options[i].integrator, "Integrator configuration (see bench)")
        ->capture_default_str();
    cmd.add_option("--csv", options[i].csv_path,
                   "Write the ground-truth trajectory (one row per ms) to this file");
    cmd.add_flag("--json", options[i].json, "Machine-readable output");
    cmd.add_flag("--truth", options[i].truth,
                 "Also detect the events from the simulator's state (the host's come from its "
                 "sensors), to compare");
    if (clients::IsHopCommand(sequences[i])) clients::AddHopFileOptions(cmd, options[i].hop);
    if (clients::IsJumpCommand(sequences[i])) {
      clients::AddJumpPlotOption(cmd, options[i].jump_plot_path);
    }
  }

  clients::TrainOptions train;
  clients::PlantOptions train_plant;
  CLI::App* train_cmd = app.add_subcommand(
      "train", "Train every rule of the fuzzy rulebase in simulation (Sec. 3.5)");
  clients::AddTrainOptions(*train_cmd, train, true);
  train_plant.Add(*train_cmd);

  sim_cli::BenchOptions bench;
  sim_cli::AddBenchCommand(app, bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? clients::kExitOk : clients::kExitUsage;
  }
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    if (sequences[i].command->parsed()) return RunSequenceCommand(sequences[i], options[i]);
  }
  if (train_cmd->parsed()) return clients::RunTrain("kurmet-sim train", train, train_plant);
  return sim_cli::RunBench(bench);
}
