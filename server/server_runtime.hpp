// Everything kurmetd runs, assembled: the operation store, the telemetry hub, the robot
// owner with its control thread, the tuner's job store and manager, the services
// (RobotService, TunerService, google.longrunning.Operations, grpc.health.v1, reflection)
// and the gRPC server. kurmetd listens on TCP; kurmetctl --local
// and the in-process tests use the same runtime through an in-process channel.
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/server.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/robot_backend.hpp"
#include "server/robot_owner.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::server {

struct ServerOptions {
  std::string listen_address = "127.0.0.1:50051";  // empty: in-process channel only
  std::string robot = "sim";                       // or galil://HOST[:PORT]
  std::string galil_path;  // empty: galil.yaml in the configs directory (--robot galil://)
  std::vector<std::string> galil_set;
  std::filesystem::path config_dir;  // empty: $KURMET_CONFIG_DIR, else beside the program
  std::string plant_path;            // empty: plant/kurmet.yaml in the configs directory
  std::vector<std::string> plant_set;
  std::string integrator = "default";
  std::filesystem::path data_dir;  // empty: operations and tuner jobs kept in memory only
  int max_concurrent_jobs = 1;     // tuner jobs running at once
  int max_queued_jobs = 16;        // tuner jobs waiting; beyond, RESOURCE_EXHAUSTED
  std::vector<std::string> mpi_launcher = {"mpirun"};  // for jobs with backend "mpi"
  std::string worker_path;  // kurmet-worker; empty: beside the running program
  bool realtime = false;
  /// The control thread's SCHED_FIFO priority: -1 picks 50 for --robot galil:// (the
  /// controller's contour must be fed every tick) and none for sim; 0: none.
  int realtime_priority = -1;
  double hold_s = 0.1;
  // Security (server/call_auth.hpp, server/tls_credentials.hpp); empty: plaintext, open.
  std::filesystem::path tls_cert;         // with tls_key: serve TLS, this certificate chain
  std::filesystem::path tls_key;          // its private key (PEM)
  std::filesystem::path auth_token_file;  // motion and job calls need this Bearer token
  bool auth_read_only = false;            // the read-only calls need it too
};

/// Bad options (unknown robot, invalid plant, address in use): the message says which.
class StartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The default --data-dir: $XDG_STATE_HOME/kurmet, else ~/.local/state/kurmet.
std::filesystem::path DefaultDataDir();

/// The backend named by options.robot: "sim", or "galil://HOST[:PORT]" (the Galil link;
/// it connects at the first sequence, so a controller not up yet is no startup error).
std::unique_ptr<RobotBackend> MakeBackend(const ServerOptions& options);

class ServerRuntime {
 public:
  /// Builds and starts everything. backend: a ready backend (tests); null: MakeBackend().
  /// Throws StartupError.
  explicit ServerRuntime(const ServerOptions& options,
                         std::unique_ptr<RobotBackend> backend = nullptr);
  ~ServerRuntime();
  ServerRuntime(const ServerRuntime&) = delete;
  ServerRuntime& operator=(const ServerRuntime&) = delete;

  /// The TCP port bound (0 without a listen address): --listen HOST:0 picks a free one.
  int port() const { return port_; }
  std::shared_ptr<grpc::Channel> InProcessChannel();

  /// The orderly stop: health NOT_SERVING, the running sequence stopped with the motors
  /// holding, the running jobs stopped after their current evaluation (they resume at the
  /// next start), telemetry streams finished, then the server shut down. Idempotent.
  void Shutdown();

  RobotOwner& owner() { return *owner_; }
  tuner::JobManager& jobs() { return *jobs_; }

 private:
  struct Services;
  std::unique_ptr<OperationStore> operations_;
  std::unique_ptr<TelemetryHub> hub_;
  std::unique_ptr<RobotOwner> owner_;
  std::unique_ptr<tuner::JobStore> job_store_;
  std::unique_ptr<tuner::JobManager> jobs_;
  std::unique_ptr<Services> services_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool shut_down_ = false;
};

}  // namespace kurmet::server
