// The kurmetctl commands, each over a gRPC channel: a TCP channel to kurmetd, or the
// in-process channel of a ServerRuntime (--local). They print to stdout, report errors on
// stderr and return the exit code (0 ok, 1 error from the server).
#pragma once

#include <grpcpp/channel.h>

#include <atomic>
#include <optional>
#include <string>

#include "clients/common/hop_files.hpp"
#include "clients/common/sequence_options.hpp"

namespace kurmet::ctl {

struct GlobalOptions {
  std::string server = "127.0.0.1:50051";
  bool local = false;
  bool json = false;
  double timeout_s = 10;  // deadline of unary calls
};

/// An enum value's name as the CLI prints it: without prefix, in lower case
/// ("MOTION_STATE_IDLE" -> "idle").
std::string EnumValueName(std::string name, const std::string& prefix);

/// The call's deadline, seconds from now.
void SetDeadline(grpc::ClientContext& context, double seconds);
/// Reports a failed call on stderr ("kurmetctl COMMAND: CODE (REASON): message", and as
/// JSON on stdout with --json); returns the exit code, 1.
int ReportError(const char* command, const GlobalOptions& g, const grpc::Status& status);

/// Cancellation from Ctrl-C: the command registers its call, the signal thread cancels it.
class Interrupt {
 public:
  static void Register(grpc::ClientContext* context);
  static void Unregister();
  /// Called by the signal thread.
  static void Fire();
  static bool fired();
};

int RunStatus(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g);
int RunHealth(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
              const std::string& service);

struct SequenceCommandOptions {
  std::string csv_path;        // the ground-truth trajectory, one row per tick
  double deadline_s = 0;       // 0: 60 s + 4 x the kind's longest robot time
  clients::HopFiles hop;       // the hop command only
  std::string jump_plot_path;  // the jump command only
};
/// Any sequence kind: RunSequence with the options the user gave, streamed to its end.
int RunSequence(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                clients::SequenceCommand& command, const SequenceCommandOptions& o);

struct TelemetryCommandOptions {
  double rate_hz = 100;
  std::string csv_path;  // empty: stdout
  std::string source = "default";
  double duration_s = 0;  // 0: until Ctrl-C
  long max_samples = 0;   // 0: unlimited
};
int RunTelemetry(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                 const TelemetryCommandOptions& o);

int RunStop(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g, bool estop);

/// `operations` (list) or `operations NAME` (one record), optionally waiting for it.
int RunOperations(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                  const std::string& name, bool wait);

}  // namespace kurmet::ctl
