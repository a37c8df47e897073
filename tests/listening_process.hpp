// A server program started for a test (kurmetd, galil-emu): told to listen on 127.0.0.1
// port 0, it prints one line "... listening on 127.0.0.1:PORT" on stdout, which gives the
// port the kernel picked; its stderr goes to a log file. Stopped with a signal; SIGKILLed
// at destruction if it still runs.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace kurmet::testing {

class ListeningProcess {
 public:
  /// Starts program with args and waits (up to start_timeout) for its listening line.
  /// Throws std::runtime_error (with the program's stderr) if it does not come.
  ListeningProcess(const std::string& program, const std::vector<std::string>& args,
                   std::chrono::seconds start_timeout = std::chrono::seconds(60));
  ~ListeningProcess();
  ListeningProcess(const ListeningProcess&) = delete;
  ListeningProcess& operator=(const ListeningProcess&) = delete;

  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }

  /// Sends the signal and waits for the exit; returns the exit code, or -signal if it died
  /// of a signal, or -1000 on timeout (then it is killed).
  int SignalAndWait(int signal_number, std::chrono::seconds timeout);
  /// The program's stderr so far.
  std::string log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::filesystem::path log_path_;
};

}  // namespace kurmet::testing
