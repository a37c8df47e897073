#include "server/server_runtime.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/server_builder.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <thread>

#include "plant/plant_config.hpp"
#include "server/call_auth.hpp"
#include "server/galil_robot_backend.hpp"
#include "server/operations_service.hpp"
#include "server/robot_service.hpp"
#include "server/sequence_proto.hpp"
#include "server/sim_robot_backend.hpp"
#include "server/tls_credentials.hpp"
#include "server/tuner_service.hpp"

namespace kurmet::server {
namespace {

// Health service names: the whole server ("") and each service.
constexpr const char* kHealthNames[] = {"", "kurmet.v1.RobotService", "kurmet.v1.TunerService",
                                        "google.longrunning.Operations"};
// How long in-flight calls get to finish at shutdown before they are cancelled.
constexpr std::chrono::seconds kShutdownGrace{2};
// After the last stream handler returned, before the transports close (see Shutdown).
constexpr std::chrono::milliseconds kStatusLinger{200};

// The token check of --auth-token-file (server/call_auth.hpp); none without one.
CallAuth CallAuthFor(const ServerOptions& options) {
  if (options.auth_token_file.empty()) {
    if (options.auth_read_only) throw StartupError("--auth-read-only needs --auth-token-file");
    return CallAuth();
  }
  if (ReadableByOthers(options.auth_token_file)) {
    spdlog::warn("token file {} can be read by others than its owner (chmod 600 it)",
                 options.auth_token_file.string());
  }
  try {
    return CallAuth(ReadTokenFile(options.auth_token_file), options.auth_read_only);
  } catch (const std::exception& e) {
    throw StartupError(e.what());
  }
}

// TLS with --tls-cert and --tls-key, plaintext without.
std::shared_ptr<grpc::ServerCredentials> ListeningCredentialsFor(const ServerOptions& options) {
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    throw StartupError("--tls-cert and --tls-key go together");
  }
  if (options.tls_cert.empty()) return grpc::InsecureServerCredentials();
  try {
    return TlsServerCredentials(options.tls_cert, options.tls_key);
  } catch (const std::exception& e) {
    throw StartupError(e.what());
  }
}

}  // namespace

struct ServerRuntime::Services {
  Services(RobotOwner& owner, TelemetryHub& hub, OperationStore& operations,
           tuner::JobManager& jobs, const std::filesystem::path& config_dir, CallAuth call_auth)
      : auth(std::move(call_auth)),
        robot(owner, hub, operations, auth, config_dir),
        tuner(jobs, auth),
        operations_service(operations, owner, jobs, auth) {}
  const CallAuth auth;  // before the services, which keep a reference
  RobotServiceImpl robot;
  TunerServiceImpl tuner;
  OperationsServiceImpl operations_service;
};

std::filesystem::path DefaultDataDir() {
  if (const char* state = std::getenv("XDG_STATE_HOME"); state && *state) {
    return std::filesystem::path(state) / "kurmet";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".local" / "state" / "kurmet";
  }
  return std::filesystem::path("kurmet-state");
}

namespace {

/// The SCHED_FIFO priority when the option asks for the default: a robot fed by the host
/// every tick gets one above every ordinary thread, below the kernel's own (99).
constexpr int kGalilControlPriority = 50;

int RealtimePriority(const ServerOptions& options) {
  if (options.realtime_priority >= 0) return options.realtime_priority;
  return options.robot.rfind("galil://", 0) == 0 ? kGalilControlPriority : 0;
}

}  // namespace

std::unique_ptr<RobotBackend> MakeBackend(const ServerOptions& options) {
  const bool galil = options.robot.rfind("galil://", 0) == 0;
  if (options.robot != "sim" && !galil) {
    throw StartupError("--robot " + options.robot +
                       ": unknown robot; allowed: sim, galil://HOST[:PORT]");
  }
  try {
    const std::string path = options.plant_path.empty()
                                 ? plant::DefaultPlantConfigPath(options.config_dir)
                                 : options.plant_path;
    if (!galil) {
      auto model =
          std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(path, options.plant_set));
      return std::make_unique<SimRobotBackend>(std::move(model),
                                               plant::NamedIntegrator(options.integrator));
    }
    galil::GalilConfig config = galil::LoadGalilConfig(
        options.galil_path.empty() ? galil::DefaultGalilConfigPath(options.config_dir)
                                   : std::filesystem::path(options.galil_path),
        options.galil_set);
    if (auto url = galil::ApplyGalilUrl(options.robot, &config); !url.ok()) {
      throw StartupError(url.problem());
    }
    // The host's model ticks at the link's segment; the plant's own overrides come last.
    std::vector<std::string> overrides = galil::HostModelOverrides(config);
    overrides.insert(overrides.end(), options.plant_set.begin(), options.plant_set.end());
    auto model = std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(path, overrides));
    return std::make_unique<GalilRobotBackend>(std::move(config), std::move(model));
  } catch (const StartupError&) {
    throw;
  } catch (const std::exception& e) {
    throw StartupError(e.what());
  }
}

ServerRuntime::ServerRuntime(const ServerOptions& options, std::unique_ptr<RobotBackend> backend) {
  // The service runs every registered kind by field name: they must agree with kurmet.v1.
  if (const auto problems = CheckKindsAgainstProto(); !problems.empty()) {
    std::string message = "the sequence kinds do not match kurmet.v1:";
    for (const auto& p : problems) message += "\n  " + p;
    throw StartupError(message);
  }
  // Before anything starts: a bad token or certificate file is a startup error.
  CallAuth call_auth = CallAuthFor(options);
  const auto credentials = ListeningCredentialsFor(options);
  if (!backend) backend = MakeBackend(options);
  try {
    operations_ = std::make_unique<OperationStore>(options.data_dir);
  } catch (const std::exception& e) {
    throw StartupError(e.what());
  }
  for (const auto& problem : operations_->load_problems()) spdlog::warn("{}", problem);
  try {
    if (!options.data_dir.empty()) std::filesystem::create_directories(options.data_dir);
    job_store_ = std::make_unique<tuner::JobStore>(
        options.data_dir.empty() ? std::filesystem::path() : options.data_dir / "tuner.sqlite");
  } catch (const std::exception& e) {
    throw StartupError(e.what());
  }
  if (options.max_concurrent_jobs < 1 || options.max_queued_jobs < 1) {
    throw StartupError("--max-concurrent-jobs and --max-queued-jobs must be at least 1");
  }
  tuner::JobManagerOptions job_options;
  job_options.max_concurrent = options.max_concurrent_jobs;
  job_options.max_queued = options.max_queued_jobs;
  job_options.environment = {options.config_dir, options.plant_path,   options.plant_set,
                             options.integrator, options.mpi_launcher, options.worker_path};
  if (job_options.environment.worker_path.empty()) {
    std::error_code error;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
    job_options.environment.worker_path = (self.parent_path() / "kurmet-worker").string();
  }
  jobs_ = std::make_unique<tuner::JobManager>(*job_store_, job_options);
  hub_ = std::make_unique<TelemetryHub>();
  owner_ = std::make_unique<RobotOwner>(
      std::move(backend), *hub_, *operations_,
      RobotOwnerOptions{options.realtime, options.hold_s, RealtimePriority(options)});
  services_ = std::make_unique<Services>(*owner_, *hub_, *operations_, *jobs_, options.config_dir,
                                         std::move(call_auth));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  if (!options.listen_address.empty()) {
    // kurmetd binds loopback unless told otherwise (README, "Security").
    builder.AddListeningPort(options.listen_address, credentials, &port_);
  }
  builder.RegisterService(&services_->robot);
  builder.RegisterService(&services_->tuner);
  builder.RegisterService(&services_->operations_service);
  server_ = builder.BuildAndStart();
  if (!server_ || (!options.listen_address.empty() && port_ == 0)) {
    owner_->Shutdown();
    jobs_->Shutdown();
    throw StartupError("cannot listen on " + options.listen_address +
                       (options.tls_cert.empty()
                            ? " (address in use or not valid?)"
                            : " (address in use or not valid, or the TLS key does not match "
                              "the certificate?)"));
  }
  for (const char* name : kHealthNames) {
    server_->GetHealthCheckService()->SetServingStatus(name, true);
  }
}

ServerRuntime::~ServerRuntime() {
  Shutdown();
}

std::shared_ptr<grpc::Channel> ServerRuntime::InProcessChannel() {
  return server_->InProcessChannel(grpc::ChannelArguments());
}

void ServerRuntime::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  server_->GetHealthCheckService()->Shutdown();  // every service NOT_SERVING from now on
  owner_->Shutdown();  // the running sequence ends, motors holding; its RunSequence call ends
  jobs_->Shutdown();   // running jobs stop after their evaluation; watch streams end
  hub_->Close();       // telemetry streams end OK
  const auto deadline = std::chrono::system_clock::now() + kShutdownGrace;
  // Let the streams send their final status before the transports close. A handler that
  // has returned has not yet delivered its status: gRPC 1.51's in-process transport, torn
  // down at once, reports UNAVAILABLE "Transport closed" to a client whose stream ended OK
  // (seen in tests/server/in_process_test.cpp). The sync API has no "status sent" hook,
  // so the runtime waits for the handlers and then lingers briefly.
  services_->robot.WaitForStreamsToEnd(deadline);
  std::this_thread::sleep_for(kStatusLinger);
  server_->Shutdown(deadline);
  server_->Wait();
}

}  // namespace kurmet::server
