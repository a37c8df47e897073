#include "galil/record_socket.hpp"

#include "galil/deadline.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string_view>

namespace kurmet::galil {
namespace {

/// The most bytes of a datagram read: any record of the family fits (kMaxRecordBytes).
constexpr std::size_t kDatagramBytes = 512;

}  // namespace

RecordSocket::~RecordSocket() {
  Close();
}

void RecordSocket::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Result<bool> RecordSocket::Open(const std::string& host, int port) {
  using R = Result<bool>;
  Close();
  peer_ = host + ":" + std::to_string(port) + " (udp)";
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
      rc != 0) {
    return R::Problem("galil " + peer_ + ": cannot resolve the host: " + ::gai_strerror(rc));
  }
  std::string last_error = "no address";
  for (addrinfo* a = found; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int fd =
        ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0 || ::connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      last_error = std::strerror(errno);
      if (fd >= 0) ::close(fd);
      continue;
    }
    fd_ = fd;
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) return R::Problem("galil " + peer_ + ": cannot open: " + last_error);
  return true;
}

Result<int> RecordSocket::AskHandle(double timeout_s) {
  using R = Result<int>;
  if (!open()) return R::Problem("galil " + peer_ + ": not open");
  static constexpr std::string_view kWho = "WH\r";
  if (::send(fd_, kWho.data(), kWho.size(), 0) != static_cast<ssize_t>(kWho.size())) {
    return R::Problem("galil " + peer_ + ": send: " + std::strerror(errno));
  }
  const SteadyClock::time_point deadline = DeadlineAfter(timeout_s);
  char buffer[kDatagramBytes];
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, PollMillisecondsLeft(deadline)) == 0) {
      return R::Problem("galil " + peer_ + ": no reply to WH");
    }
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return R::Problem("galil " + peer_ + ": recv: " + std::strerror(errno));
    }
    const std::string_view reply(buffer, static_cast<std::size_t>(n));
    // "IHx\r\n:", x = A-H (galil.md §2.1); anything else is a stray record.
    if (reply.size() >= 3 && reply.substr(0, 2) == "IH" && reply[2] >= 'A' && reply[2] <= 'H') {
      return reply[2] - 'A';
    }
  }
}

void RecordSocket::SendBestEffort(std::string_view datagram) {
  if (open()) (void)::send(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT);
}

void RecordSocket::DropQueued() {
  if (!open()) return;
  char buffer[kDatagramBytes];
  while (::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT) > 0) {
  }
}

Result<DataRecord> RecordSocket::Receive(SteadyClock::time_point deadline) {
  using R = Result<DataRecord>;
  if (!open()) return R::Problem("galil " + peer_ + ": not open");
  std::uint8_t buffer[kDatagramBytes];
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n >= 0) {
      Result<DataRecord> record =
          DecodeDataRecord(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
      if (!record.ok()) return R::Problem("galil " + peer_ + ": " + record.problem());
      return record;
    }
    if (errno != EAGAIN && errno != EINTR) {
      return R::Problem("galil " + peer_ + ": recv: " + std::strerror(errno));
    }
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, PollMillisecondsLeft(deadline)) == 0) {
      return R::Problem("galil " + peer_ + ": no data record within the timeout");
    }
  }
}

}  // namespace kurmet::galil
