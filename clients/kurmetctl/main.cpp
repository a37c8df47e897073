// kurmetctl: drives kurmetd over gRPC (README "kurmetctl"). With --local no server process
// is needed: the same services run in this process behind an in-process channel, on the
// simulated robot, so every command also works offline and in tests.
//
// `rulebase ...` works on files only and never connects.
//
// Exit codes: 0 success, 1 an error from the server (its code, reason and message are
// printed) or a failure to write, 2 bad usage or a bad input file.
#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <thread>

#include "clients/common/hop_files.hpp"
#include "clients/common/jump_plot.hpp"
#include "clients/common/plant_options.hpp"
#include "clients/common/rulebase_train.hpp"
#include "clients/common/sequence_options.hpp"
#include "clients/kurmetctl/commands.hpp"
#include "clients/kurmetctl/job_commands.hpp"
#include "clients/kurmetctl/rulebase_commands.hpp"
#include "clients/kurmetctl/server_channel.hpp"
#include "plant/config_location.hpp"
#include "server/server_runtime.hpp"

namespace {

using kurmet::clients::kExitOk;
using kurmet::clients::kExitUsage;

}  // namespace

int main(int argc, char** argv) {
  using namespace kurmet;
  ctl::GlobalOptions global;
  server::ServerOptions local;  // --local only
  local.listen_address.clear();
  local.data_dir.clear();
  std::string local_log_level = "warn";

  CLI::App app{
      "kurmetctl: drive the kurmet server (kurmetd), or run its services in-process "
      "with --local"};
  app.require_subcommand(1);
  app.fallthrough();  // global options may come after the command too
  app.add_option("--server", global.server, "kurmetd address, HOST:PORT")->capture_default_str();
  ctl::ChannelSecurity security;
  app.add_option("--token-file", security.token_file,
                 "Send the token in this file (kurmetd --auth-token-file) with every call")
      ->type_name("FILE");
  app.add_option("--tls-ca", security.tls_ca,
                 "Connect with TLS, the server's certificate checked against this CA (PEM)")
      ->type_name("FILE");
  app.add_flag("--tls", security.tls,
               "Connect with TLS, the server's certificate checked against the system's CAs");
  app.add_flag("--local", global.local,
               "No server process: run the services in-process on the simulated robot");
  app.add_flag("--json", global.json, "Machine-readable output on stdout");
  app.add_option("--timeout", global.timeout_s, "Deadline of short calls (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  clients::PlantOptions local_plant;
  local_plant.Add(app, "With --local: ");
  app.add_option("--integrator", local.integrator, "With --local: integrator configuration")
      ->capture_default_str();
  app.add_flag("--realtime", local.realtime, "With --local: pace the robot to the wall clock");
  app.add_option("--data-dir", local.data_dir,
                 "With --local: keep operation records here (default: in memory only)");
  app.add_option("--local-log-level", local_log_level,
                 "With --local: log level of the in-process server (stderr)")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  CLI::App* status_cmd = app.add_subcommand(
      "status", "Backend, connection, motion state, running sequence, last fault");
  std::string health_service;
  CLI::App* health_cmd = app.add_subcommand("health", "gRPC health check (grpc.health.v1)");
  health_cmd->add_option("--service", health_service, "Service name (default: the whole server)");

  // One command per sequence kind, with the kind's options (those of kurmet-sim).
  std::vector<clients::SequenceCommand> sequences = clients::AddSequenceCommands(app);
  std::vector<ctl::SequenceCommandOptions> sequence_options(sequences.size());
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    CLI::App& cmd = *sequences[i].command;
    cmd.add_option("--csv", sequence_options[i].csv_path,
                   "Write the ground-truth trajectory (one row per ms, the kurmet-sim columns) to "
                   "this file");
    cmd.add_option("--deadline", sequence_options[i].deadline_s,
                   "Deadline of the call (s; default 60 + 4 x the longest robot time)");
    if (clients::IsHopCommand(sequences[i])) {
      clients::AddHopFileOptions(cmd, sequence_options[i].hop);
    }
    if (clients::IsJumpCommand(sequences[i])) {
      clients::AddJumpPlotOption(cmd, sequence_options[i].jump_plot_path);
    }
  }

  // The rulebase commands (in process, no server): training, and the file commands.
  CLI::App* rulebase_cmd = app.add_subcommand(
      "rulebase",
      "The fuzzy rulebase (thesis Sec. 3.4-3.5): train, show, FLL export/import, eval, curves; "
      "no server needed");
  rulebase_cmd->require_subcommand(1);
  clients::TrainOptions train;
  CLI::App* train_cmd = rulebase_cmd->add_subcommand(
      "train", "Train every rule in simulation (Sec. 3.5) on the --plant model");
  clients::AddTrainOptions(*train_cmd, train, false);
  ctl::RulebaseCommands rulebase;
  ctl::AddRulebaseCommands(*rulebase_cmd, rulebase);

  // Tuning: jobs of the server's tuner (TunerService); with --local, of an in-process one.
  CLI::App* tune_cmd = app.add_subcommand(
      "tune",
      "Submit a tuner job (NLopt, pagmo2, Ipopt) to the server; --wait watches it to its end");
  tune_cmd->require_subcommand(1);
  ctl::TuneOptions tune_jump;
  tune_jump.algorithm = "cobyla";
  CLI::App* tune_jump_cmd = tune_cmd->add_subcommand(
      "jump",
      "The highest safe primary jump over Table 5.1's primary and recovery values, from the "
      "drop launch on the server's plant");
  ctl::AddTuneOptions(*tune_jump_cmd, tune_jump, "jump");
  ctl::TuneOptions tune_hop;
  tune_hop.algorithm = "pso_gen";  // a sweep's stable span moves in steps: a local search stalls
  CLI::App* tune_hop_cmd = tune_cmd->add_subcommand(
      "hop",
      "Table 3.2's hopping state machine for efficiency (the least thrust holding a hop "
      "height) or the widest stable range, apart from any rulebase; the result is a hopping "
      "configuration");
  ctl::AddTuneOptions(*tune_hop_cmd, tune_hop, "hop");
  ctl::TuneOptions tune_train;
  CLI::App* tune_train_cmd = tune_cmd->add_subcommand(
      "train",
      "Train a fuzzy rulebase (Sec. 3.5, Table 3.4) as a job of the server, for its hopping "
      "configuration or --params; the result is a rulebase file");
  ctl::AddTuneOptions(*tune_train_cmd, tune_train, "train");
  ctl::TuneOptions tune_adapt;
  CLI::App* tune_adapt_cmd = tune_cmd->add_subcommand(
      "adapt",
      "Hop a profile --runs times with on-line adaptation (Sec. 3.6) as a job of the server, "
      "each run from the adaptation the one before left; the result is an adaptation file");
  ctl::AddTuneOptions(*tune_adapt_cmd, tune_adapt, "adapt");
  ctl::TuneOptions tune_calibrate;
  tune_calibrate.algorithm = "ipopt";
  tune_calibrate.max_stall_evaluations = 60;  // the drop's servos make the fit's last steps noisy
  CLI::App* tune_calibrate_cmd = tune_cmd->add_subcommand(
      "calibrate",
      "Fit the plant's unknown parameters (Sec. 2.5.2) to a logged drop by least squares "
      "(Ipopt); the result is a plant file");
  ctl::AddTuneOptions(*tune_calibrate_cmd, tune_calibrate, "calibrate");
  ctl::JobsOptions jobs;
  CLI::App* jobs_cmd = nullptr;
  ctl::AddJobsCommand(app, jobs, jobs_cmd);

  ctl::TelemetryCommandOptions telemetry;
  CLI::App* telemetry_cmd = app.add_subcommand(
      "telemetry", "Stream samples of the robot while anything runs, as CSV, until Ctrl-C");
  telemetry_cmd->add_option("--rate-hz", telemetry.rate_hz, "Samples per second, (0, 1000]")
      ->capture_default_str();
  telemetry_cmd->add_option("--csv", telemetry.csv_path, "Write to this file (default: stdout)");
  telemetry_cmd->add_option("--source", telemetry.source, "default, ground-truth or sensors")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "ground-truth", "sensors"}));
  telemetry_cmd->add_option("--duration", telemetry.duration_s,
                            "Stop after this many wall-clock seconds (default: until Ctrl-C)");
  telemetry_cmd->add_option("--max-samples", telemetry.max_samples,
                            "Stop after this many samples (default: no limit)");

  bool stop_estop = false;
  CLI::App* stop_cmd = app.add_subcommand(
      "stop", "End the running sequence: motors hold, then the robot reports idle");
  stop_cmd->add_flag("--estop", stop_estop,
                     "Emergency stop: turn the motors off at once, whether or not a sequence "
                     "runs (a simulated robot holds them instead)");

  std::string operation_name;
  bool operation_wait = false;
  CLI::App* operations_cmd = app.add_subcommand(
      "operations", "List the operations (sequences run), or show one (google.longrunning)");
  operations_cmd->add_option("name", operation_name, "operations/...: show this one");
  operations_cmd->add_flag("--wait", operation_wait, "Wait (up to --timeout) until it is done");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  if (ctl::RulebaseCommandParsed(rulebase)) {
    return ctl::RunRulebase(rulebase, global.json, std::cin, std::cout, std::cerr);
  }

  if (train_cmd->parsed()) {
    train.json = global.json;
    return clients::RunTrain("kurmetctl rulebase train", train, local_plant);
  }

  // Ctrl-C cancels the call in flight (a sequence then ends with the motors holding).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    ctl::Interrupt::Fire();
  }).detach();

  std::unique_ptr<server::ServerRuntime> runtime;
  std::shared_ptr<grpc::Channel> channel;
  if (global.local) {
    // stdout is the command's output (--json): the in-process server logs on stderr.
    spdlog::set_default_logger(spdlog::stderr_color_mt("kurmetctl"));
    spdlog::set_level(spdlog::level::from_str(local_log_level));
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l kurmetctl --local: %v");
    local.config_dir = local_plant.config_dir;
    local.plant_path = local_plant.plant_path;
    local.plant_set = local_plant.plant_set;
    try {
      runtime = std::make_unique<server::ServerRuntime>(local);
    } catch (const std::exception& e) {
      std::cerr << "kurmetctl: " << e.what() << "\n";
      return kExitUsage;
    }
    channel = runtime->InProcessChannel();
  } else {
    try {
      channel = ctl::ConnectToServer(global.server, security);
    } catch (const std::exception& e) {
      std::cerr << "kurmetctl: " << e.what() << "\n";
      return kExitUsage;
    }
  }

  int code = kExitOk;
  if (status_cmd->parsed()) code = ctl::RunStatus(channel, global);
  if (health_cmd->parsed()) code = ctl::RunHealth(channel, global, health_service);
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    if (sequences[i].command->parsed()) {
      code = ctl::RunSequence(channel, global, sequences[i], sequence_options[i]);
    }
  }
  if (telemetry_cmd->parsed()) code = ctl::RunTelemetry(channel, global, telemetry);
  if (stop_cmd->parsed()) code = ctl::RunStop(channel, global, stop_estop);
  if (tune_jump_cmd->parsed()) code = ctl::RunTune(channel, global, tune_jump, "jump");
  if (tune_hop_cmd->parsed()) code = ctl::RunTune(channel, global, tune_hop, "hop");
  if (tune_train_cmd->parsed()) code = ctl::RunTune(channel, global, tune_train, "train");
  if (tune_adapt_cmd->parsed()) code = ctl::RunTune(channel, global, tune_adapt, "adapt");
  if (tune_calibrate_cmd->parsed())
    code = ctl::RunTune(channel, global, tune_calibrate, "calibrate");
  if (jobs_cmd->parsed()) code = ctl::RunJobs(channel, global, jobs);
  if (operations_cmd->parsed())
    code = ctl::RunOperations(channel, global, operation_name, operation_wait);
  if (runtime) runtime->Shutdown();
  return code;
}
