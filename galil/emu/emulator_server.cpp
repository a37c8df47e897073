#include "galil/emu/emulator_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

namespace kurmet::galil::emu {
namespace {

/// The listen backlog: the controller's handles and a few more to refuse.
constexpr int kListenBacklog = 16;
/// The largest datagram or read taken at once.
constexpr std::size_t kReadBytes = 4096;
/// The longest command line kept before its CR (galil.md §1.2: 80 characters per line; DL
/// text lines too); longer input is dropped up to the next CR.
constexpr std::size_t kMaxLineBytes = 1024;
/// Choice: a pacing deadline missed by more than this is given up (the samples it owed are
/// not run in a burst; emulated time slips against the wall instead).
constexpr std::chrono::milliseconds kMaxLag{100};
/// Choice: how much faster than its pace a late sample thread may run to catch up. A real
/// controller never lags; the link keeps a few segments queued and is fed by the records,
/// so it keeps up with twice the pace but not with a burst.
constexpr std::int64_t kCatchUpFactor = 2;
/// --fragment-replies: chunk sizes and the pause between chunks that makes them separate
/// TCP segments.
constexpr int kMinFragmentBytes = 1;
constexpr int kMaxFragmentBytes = 7;
constexpr std::chrono::microseconds kFragmentPause{200};
/// Ports tried when port 0 lets the kernel pick: TCP's pick may be taken for UDP.
constexpr int kPortAttempts = 20;

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

std::string Ip(const sockaddr_in& a) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
  return text;
}

/// The lines complete in pending (each ending in CR, LF dropped); pending keeps the rest.
std::vector<std::string> TakeLines(std::string& pending) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t cr; (cr = pending.find('\r', start)) != std::string::npos; start = cr + 1) {
    std::string line = pending.substr(start, cr - start);
    std::erase(line, '\n');
    lines.push_back(std::move(line));
  }
  pending.erase(0, start);
  if (pending.size() > kMaxLineBytes) pending.clear();
  return lines;
}

}  // namespace

EmulatorServer::EmulatorServer(EmulatedController& controller, const ServerOptions& options)
    : controller_(controller), options_(options) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  if (inet_pton(AF_INET, options.host.c_str(), &address.sin_addr) != 1) {
    throw std::runtime_error("--listen: '" + options.host + "' is not an IPv4 address");
  }
  for (int attempt = 0; attempt < kPortAttempts && udp_fd_ < 0; ++attempt) {
    listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) Fail("socket");
    const int one = 1;
    setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    address.sin_port = htons(static_cast<std::uint16_t>(options.port));
    if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      Fail("--listen: cannot bind TCP " + options.host + ":" + std::to_string(options.port));
    }
    if (listen(listen_fd_, kListenBacklog) != 0) Fail("listen");
    socklen_t length = sizeof address;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length);
    udp_fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (udp_fd_ < 0) Fail("socket");
    if (bind(udp_fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0) break;
    const int bind_errno = errno;
    close(udp_fd_);
    udp_fd_ = -1;
    close(listen_fd_);
    listen_fd_ = -1;
    errno = bind_errno;
    if (options.port != 0) Fail("--listen: cannot bind UDP port " + std::to_string(options.port));
  }
  if (udp_fd_ < 0) Fail("--listen: no port free for both TCP and UDP");
  port_ = ntohs(address.sin_port);
  if (pipe2(wake_pipe_, O_CLOEXEC | O_NONBLOCK) != 0) Fail("pipe");
  std::lock_guard lock(mutex_);
  controller_.SetControllerAddress(options.host);
}

EmulatorServer::~EmulatorServer() {
  for (const auto& [fd, connection] : connections_) close(fd);
  for (int fd : {listen_fd_, udp_fd_, wake_pipe_[0], wake_pipe_[1]}) {
    if (fd >= 0) close(fd);
  }
}

void EmulatorServer::RequestStop() {
  stop_.store(true);
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = write(wake_pipe_[1], &byte, 1);
}

std::unique_lock<std::mutex> EmulatorServer::LockForCommands() {
  // Announced, so that a sample thread that runs behind lets the commands in between two
  // samples (std::mutex is not fair).
  ++waiting_commands_;
  std::unique_lock lock(mutex_);
  --waiting_commands_;
  return lock;
}

void EmulatorServer::SampleLoop() {
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const auto to_ns = [](const timespec& t) {
    return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
  };
  std::int64_t deadline_ns = to_ns(next);
  std::int64_t previous_wake_ns = deadline_ns;
  std::vector<std::pair<sockaddr_in, EmulatedController::RecordDelivery>> sends;
  double sample_s = 0;
  bool fault_reported = false;
  while (!stop_.load()) {
    sends.clear();
    while (waiting_commands_.load() > 0) std::this_thread::yield();
    {
      std::lock_guard lock(mutex_);
      for (const auto& delivery : controller_.Sample()) {
        const HandleInfo& info = controller_.handle(delivery.handle);
        sockaddr_in peer{};
        peer.sin_family = AF_INET;
        peer.sin_port = htons(static_cast<std::uint16_t>(info.peer_port));
        inet_pton(AF_INET, info.peer_ip.c_str(), &peer.sin_addr);
        sends.emplace_back(peer, delivery);
      }
      sample_s = controller_.sample_s();
      if (!fault_reported && !controller_.plant().fault().empty()) {
        // The plant froze (emulated_plant.hpp): said once on stderr, the emulator goes on.
        std::fprintf(stderr, "galil-emu: the plant simulation failed and is frozen: %s\n",
                     controller_.plant().fault().c_str());
        fault_reported = true;
      }
    }
    for (const auto& [peer, delivery] : sends) {
      sendto(udp_fd_, delivery.record.data(), delivery.record.size(), MSG_DONTWAIT,
             reinterpret_cast<const sockaddr*>(&peer), sizeof peer);
    }
    const auto period_ns = static_cast<std::int64_t>(std::llround(sample_s / options_.speed * 1e9));
    deadline_ns += period_ns;
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t now_ns = to_ns(now);
    if (now_ns - deadline_ns > std::chrono::nanoseconds(kMaxLag).count()) deadline_ns = now_ns;
    // A late sample thread catches up at most kCatchUpFactor times faster than its pace: a
    // burst of samples would empty a host's contour queue faster than any host refills it.
    const std::int64_t wake_ns =
        std::max(deadline_ns, previous_wake_ns + period_ns / kCatchUpFactor);
    previous_wake_ns = std::max(wake_ns, now_ns);
    if (wake_ns <= now_ns) continue;
    const timespec wake{static_cast<time_t>(wake_ns / 1'000'000'000),
                        static_cast<long>(wake_ns % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
    }
  }
}

void EmulatorServer::Write(int fd, const std::string& bytes) {
  if (!options_.fragment_replies) {
    send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    return;
  }
  std::uniform_int_distribution<int> size(kMinFragmentBytes, kMaxFragmentBytes);
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n =
        std::min(bytes.size() - at, static_cast<std::size_t>(size(fragment_random_)));
    if (send(fd, bytes.data() + at, n, MSG_NOSIGNAL) < 0) return;
    at += n;
    std::this_thread::sleep_for(kFragmentPause);
  }
}

void EmulatorServer::Accept() {
  sockaddr_in peer{};
  socklen_t length = sizeof peer;
  const int fd = accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer), &length, SOCK_CLOEXEC);
  if (fd < 0) return;
  std::optional<int> handle;
  {
    const auto lock = LockForCommands();
    handle = controller_.OpenHandle(HandleKind::kTcp, Ip(peer), ntohs(peer.sin_port), port_);
  }
  if (!handle) {
    // All eight handles are taken: the connection is reset at once (galil.md §1.1).
    const linger reset{1, 0};
    setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
    close(fd);
    return;
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  connections_[fd] = Connection{fd, *handle, {}};
}

bool EmulatorServer::ReadConnection(Connection& connection) {
  char buffer[kReadBytes];
  const ssize_t n = recv(connection.fd, buffer, sizeof buffer, 0);
  if (n <= 0) return false;
  connection.pending.append(buffer, static_cast<std::size_t>(n));
  for (const std::string& line : TakeLines(connection.pending)) {
    std::string reply;
    {
      const auto lock = LockForCommands();
      reply = controller_.Execute(connection.handle, line);
    }
    if (!reply.empty()) Write(connection.fd, reply);
    CloseHandlesClosedByController();
    if (!connections_.contains(connection.fd)) return true;  // its own handle was closed
  }
  return true;
}

void EmulatorServer::ReadDatagram() {
  char buffer[kReadBytes];
  sockaddr_in peer{};
  socklen_t length = sizeof peer;
  const ssize_t n =
      recvfrom(udp_fd_, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&peer), &length);
  if (n <= 0) return;
  const Peer key{peer.sin_addr.s_addr, peer.sin_port};
  std::string pending(buffer, static_cast<std::size_t>(n));
  if (pending.back() != '\r') pending += '\r';  // a datagram is whole: its last line too
  std::string reply;
  {
    const auto lock = LockForCommands();
    auto it = udp_handles_.find(key);
    if (it == udp_handles_.end()) {
      // A new UDP master takes a handle with its first datagram (galil.md §1.1).
      const std::optional<int> handle =
          controller_.OpenHandle(HandleKind::kUdp, Ip(peer), ntohs(peer.sin_port), port_);
      if (!handle) return;
      it = udp_handles_.emplace(key, *handle).first;
    }
    for (const std::string& line : TakeLines(pending))
      reply += controller_.Execute(it->second, line);
  }
  if (!reply.empty()) {
    sendto(udp_fd_, reply.data(), reply.size(), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&peer),
           sizeof peer);
  }
  CloseHandlesClosedByController();
}

void EmulatorServer::CloseConnection(int fd) {
  const auto it = connections_.find(fd);
  if (it == connections_.end()) return;
  {
    const auto lock = LockForCommands();
    controller_.CloseHandle(it->second.handle);
  }
  close(fd);
  connections_.erase(it);
}

void EmulatorServer::CloseHandlesClosedByController() {
  std::vector<int> closed;
  {
    const auto lock = LockForCommands();
    closed = controller_.TakeClosedHandles();
  }
  for (int handle : closed) {
    for (auto it = connections_.begin(); it != connections_.end(); ++it) {
      if (it->second.handle != handle) continue;
      close(it->first);
      connections_.erase(it);
      break;
    }
    std::erase_if(udp_handles_, [handle](const auto& entry) { return entry.second == handle; });
  }
}

void EmulatorServer::Run() {
  std::thread sampler([this] { SampleLoop(); });
  std::vector<pollfd> fds;
  while (!stop_.load()) {
    fds.clear();
    fds.push_back({wake_pipe_[0], POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({udp_fd_, POLLIN, 0});
    for (const auto& [fd, connection] : connections_) fds.push_back({fd, POLLIN, 0});
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[1].revents & POLLIN) Accept();
    if (fds[2].revents & POLLIN) ReadDatagram();
    for (std::size_t i = 3; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      const auto it = connections_.find(fds[i].fd);
      if (it == connections_.end()) continue;  // closed by an IH of another connection
      if (!ReadConnection(it->second)) CloseConnection(fds[i].fd);
    }
  }
  stop_.store(true);
  sampler.join();
  std::lock_guard lock(mutex_);
  controller_.MotorsOff();
}

}  // namespace kurmet::galil::emu
