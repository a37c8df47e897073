// A real kurmetd started for a test: on 127.0.0.1 port 0 (the kernel picks a free port,
// which kurmetd prints), stopped with SIGTERM; its exit status is checked.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace kurmet::testing {

class KurmetdProcess {
 public:
  /// Starts kurmetd with these extra arguments and waits until it listens. Throws
  /// std::runtime_error (with kurmetd's stderr) if it does not.
  explicit KurmetdProcess(const std::vector<std::string>& args);
  /// SIGKILLs the process if it still runs.
  ~KurmetdProcess();
  KurmetdProcess(const KurmetdProcess&) = delete;
  KurmetdProcess& operator=(const KurmetdProcess&) = delete;

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }

  /// Sends the signal and waits for the exit; returns the exit code, or -signal if it died
  /// of a signal, or -1000 on timeout (then it is killed).
  int SignalAndWait(int signal_number, std::chrono::seconds timeout);
  /// kurmetd's log (stderr) so far.
  std::string log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::filesystem::path log_path_;
};

}  // namespace kurmet::testing
