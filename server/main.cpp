// kurmetd: the gRPC server that owns the robot (README "kurmetd").
//
// SIGINT / SIGTERM are blocked in every thread and taken by one waiting thread, which
// starts the orderly shutdown (the running sequence ends with the motors holding, streams
// finish) and lets main return 0. No work happens in a signal handler.
#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "plant/config_location.hpp"
#include "server/server_runtime.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

// 127.x.y.z, [::1] or localhost: reachable from this machine only.
bool IsLoopbackHost(const std::string& host) {
  return host.rfind("127.", 0) == 0 || host == "[::1]" || host == "localhost";
}

}  // namespace

int main(int argc, char** argv) {
  using kurmet::server::ServerOptions;
  ServerOptions options;
  options.data_dir = kurmet::server::DefaultDataDir();
  std::string log_level = "info";

  CLI::App app{"kurmetd: the kurmet server; owns the robot and runs motion sequences on request"};
  app.add_option("--listen", options.listen_address,
                 "Address to listen on, HOST:PORT (port 0: any free port, printed at start)")
      ->capture_default_str();
  app.add_option("--robot", options.robot,
                 "Robot backend: sim (the simulated KURMET), or galil://HOST[:PORT] (a Galil "
                 "DMC-4040 or galil-emu; port default: the Galil configuration's, 23)")
      ->capture_default_str();
  app.add_option("--galil", options.galil_path,
                 "Galil link configuration for --robot galil:// (YAML; default: galil.yaml in "
                 "the configs directory)");
  app.add_option("--galil-set", options.galil_set,
                 "Override a Galil configuration value: dotted.key=value (repeatable)");
  app.add_option("--config-dir", options.config_dir,
                 std::string("Directory of the configuration files ") +
                     kurmet::plant::kConfigDirDefaultHelp)
      ->type_name("DIR");
  app.add_option(
      "--plant", options.plant_path,
      "Plant configuration: the simulated robot (--robot sim) or the host's model of the "
      "real one (YAML; default: plant/kurmet.yaml in the configs directory)");
  app.add_option("--plant-set", options.plant_set,
                 "Override a plant parameter: dotted.key=value (repeatable)");
  app.add_option("--integrator", options.integrator,
                 "Integrator configuration for --robot sim (kurmet-sim bench --help lists them)")
      ->capture_default_str();
  app.add_option("--data-dir", options.data_dir,
                 "Where operation records and the tuner's jobs (tuner.sqlite) are kept (created "
                 "if missing)")
      ->capture_default_str();
  app.add_option("--max-concurrent-jobs", options.max_concurrent_jobs,
                 "Tuner jobs that run at once, each on its own thread")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--max-queued-jobs", options.max_queued_jobs,
                 "Tuner jobs that may wait; a submit beyond is refused (RESOURCE_EXHAUSTED)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  std::string mpi_launcher = "mpirun";
  app.add_option("--mpi-launcher", mpi_launcher,
                 "How tuner jobs with backend mpi start their workers: the command and its "
                 "options, split at spaces (e.g. \"mpirun --hostfile hosts\"); -np N and "
                 "kurmet-worker are added")
      ->capture_default_str();
  app.add_option("--worker", options.worker_path,
                 "The kurmet-worker program for backend mpi (default: beside kurmetd)");
  app.add_option("--rt-priority", options.realtime_priority,
                 "SCHED_FIFO priority of the control thread, 1-99 (0: none; -1: 50 for "
                 "--robot galil://, none for sim)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 99));
  app.add_flag("--realtime", options.realtime,
               "Pace the simulated robot to the wall clock (default: as fast as it goes)");
  app.add_option("--hold-s", options.hold_s,
                 "How long the motors are commanded to hold after a stop (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--tls-cert", options.tls_cert,
                 "Serve TLS with this certificate chain (PEM; needs --tls-key)")
      ->type_name("FILE");
  app.add_option("--tls-key", options.tls_key, "The private key of --tls-cert (PEM)")
      ->type_name("FILE");
  app.add_option("--auth-token-file", options.auth_token_file,
                 "Every call that moves the robot or creates, cancels or deletes a job or an "
                 "operation needs 'authorization: Bearer TOKEN' metadata, TOKEN this file's "
                 "content, trimmed (kurmetctl --token-file)")
      ->type_name("FILE");
  app.add_flag("--auth-read-only", options.auth_read_only,
               "With --auth-token-file: the read-only calls (status, telemetry, get, list, "
               "wait, watch) need the token too (default: they are open)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  options.mpi_launcher.clear();
  for (std::size_t at = 0; at < mpi_launcher.size();) {
    const std::size_t end = std::min(mpi_launcher.find(' ', at), mpi_launcher.size());
    if (end > at) options.mpi_launcher.push_back(mpi_launcher.substr(at, end - at));
    at = end + 1;
  }
  // Logs on stderr: stdout carries only the "listening on" line.
  spdlog::set_default_logger(spdlog::stderr_color_mt("kurmetd"));
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ kurmetd: %v");

  // Before any thread exists, so that every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<kurmet::server::ServerRuntime> runtime;
  try {
    runtime = std::make_unique<kurmet::server::ServerRuntime>(options);
  } catch (const kurmet::server::StartupError& e) {
    std::cerr << "kurmetd: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "kurmetd: " << e.what() << "\n";
    return kExitError;
  }
  const std::string host = options.listen_address.substr(0, options.listen_address.rfind(':'));
  // One line on stdout, for scripts and tests that start kurmetd on port 0.
  std::cout << "kurmetd: listening on " << host << ":" << runtime->port() << std::endl;
  if (!IsLoopbackHost(host) && options.auth_token_file.empty()) {
    spdlog::warn("listening on {} without --auth-token-file: whoever reaches it can move the robot",
                 host);
  } else if (!IsLoopbackHost(host) && options.tls_cert.empty()) {
    spdlog::warn("listening on {} without TLS: the token travels in the clear", host);
  }
  const kurmet::v1::RobotStatus status = runtime->owner().Status();
  spdlog::info("robot {} (integrator '{}'{}), operations in {}", status.backend(),
               status.integrator(), options.realtime ? ", real time" : "",
               options.data_dir.string());

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  spdlog::info("{}: stopping the robot and shutting down", strsignal(signal_number));
  runtime->Shutdown();
  spdlog::info("shut down");
  return kExitOk;
}
