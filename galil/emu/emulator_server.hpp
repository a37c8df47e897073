// galil-emu's sockets (galil.md §1.1): a TCP listener whose connections take the
// controller's Ethernet handles (a ninth is reset at once), a UDP socket on the same port
// number on which every new peer takes a handle and each datagram's commands are answered in
// one datagram, and the DR records sent as UDP datagrams to their handles' peers. One thread
// serves the sockets; a second steps the controller one sample at a time, paced to real
// time times the speed on absolute deadlines. Commands and samples take turns under one
// mutex.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <utility>

#include "galil/emu/emulated_controller.hpp"

namespace kurmet::galil::emu {

struct ServerOptions {
  std::string host = "127.0.0.1";  // IPv4 address to listen on
  int port = 0;                    // TCP and UDP; 0: a free one
  double speed = 1;                // emulated time per wall time, > 0
  bool fragment_replies = false;   // write every reply in small random chunks (case 30)
};

class EmulatorServer {
 public:
  /// Binds the sockets; throws std::runtime_error naming what failed.
  EmulatorServer(EmulatedController& controller, const ServerOptions& options);
  ~EmulatorServer();
  EmulatorServer(const EmulatorServer&) = delete;
  EmulatorServer& operator=(const EmulatorServer&) = delete;

  int port() const { return port_; }
  /// Serves until RequestStop(); then turns every motor off.
  void Run();
  /// Async-signal-safe: makes Run() return.
  void RequestStop();

 private:
  struct Connection {
    int fd = -1;
    int handle = 0;
    std::string pending;  // bytes of an unfinished line
  };
  using Peer = std::pair<std::uint32_t, std::uint16_t>;  // address, port (network order)

  void SampleLoop();
  /// The mutex for the socket thread's commands.
  std::unique_lock<std::mutex> LockForCommands();
  void Accept();
  /// False when the connection is to be closed.
  bool ReadConnection(Connection& connection);
  void ReadDatagram();
  void CloseConnection(int fd);
  /// Closes the connections and forgets the peers of the handles IH closed.
  void CloseHandlesClosedByController();
  void Write(int fd, const std::string& bytes);

  EmulatedController& controller_;
  ServerOptions options_;
  std::mutex mutex_;  // guards controller_
  int port_ = 0;
  int listen_fd_ = -1;
  int udp_fd_ = -1;
  int wake_pipe_[2] = {-1, -1};
  std::atomic<bool> stop_{false};
  std::atomic<int> waiting_commands_{0};   // socket-thread commands waiting for mutex_
  std::map<int, Connection> connections_;  // by fd
  std::map<Peer, int> udp_handles_;        // UDP peer -> handle
  std::mt19937 fragment_random_{20261220};
};

}  // namespace kurmet::galil::emu
