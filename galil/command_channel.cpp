#include "galil/command_channel.hpp"

#include "galil/deadline.hpp"
#include "galil/number_format.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace kurmet::galil {
namespace {

/// The sentinel query that ends an uncounted exchange (its value: 31415).
constexpr std::string_view kSentinelQuery = "MG 31415";

bool IsSentinel(const Reply& reply) {
  if (reply.kind != Reply::Kind::kValue) return false;
  const Result<double> value = ParseGalilNumber(reply.text);
  return value.ok() && value.value() == 31415.0;
}

}  // namespace

CommandChannel::~CommandChannel() {
  Close();
}

void CommandChannel::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  parser_.Reset();
}

std::string CommandChannel::Fail(std::string why) {
  Close();
  return "galil " + peer_ + ": " + why;
}

Result<bool> CommandChannel::Connect(const std::string& host, int port, double timeout_s) {
  using R = Result<bool>;
  Close();
  peer_ = host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
      rc != 0) {
    return R::Problem(Fail(std::string("cannot resolve the host: ") + ::gai_strerror(rc)));
  }
  std::string last_error = "no address";
  const SteadyClock::time_point deadline = DeadlineAfter(timeout_s);
  for (addrinfo* a = found; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int fd =
        ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      last_error = std::strerror(errno);
      continue;
    }
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, PollMillisecondsLeft(deadline));
      int error = 0;
      socklen_t length = sizeof error;
      if (rc == 1 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) == 0 && error == 0) {
        rc = 0;
      } else {
        last_error = rc == 0 ? "connect timed out" : std::strerror(error != 0 ? error : errno);
        rc = -1;
      }
    } else if (rc != 0) {
      last_error = std::strerror(errno);
    }
    if (rc != 0) {
      ::close(fd);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
    fd_ = fd;
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) return R::Problem(Fail("cannot connect: " + last_error));
  return true;
}

Result<bool> CommandChannel::Drain(double quiet_s) {
  using R = Result<bool>;
  if (!open()) return R::Problem(Fail("not connected"));
  std::uint8_t buffer[512];
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(quiet_s * 1000.0));
    if (rc == 0) return true;
    if (rc < 0) return R::Problem(Fail(std::string("poll: ") + std::strerror(errno)));
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n == 0) return R::Problem(Fail("the controller closed the connection"));
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return R::Problem(Fail(std::string("recv: ") + std::strerror(errno)));
    }
  }
}

Result<bool> CommandChannel::WriteAll(std::string_view bytes, double timeout_s) {
  using R = Result<bool>;
  const SteadyClock::time_point deadline = DeadlineAfter(timeout_s);
  while (!bytes.empty()) {
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return R::Problem(Fail(std::string("send: ") + std::strerror(errno)));
    }
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, PollMillisecondsLeft(deadline)) == 0) {
      return R::Problem(Fail("send timed out"));
    }
  }
  return true;
}

Result<Reply> CommandChannel::AwaitReply(double timeout_s) {
  using R = Result<Reply>;
  const SteadyClock::time_point deadline = DeadlineAfter(timeout_s);
  std::uint8_t buffer[1024];
  for (;;) {
    while (parser_.NextUnsolicited()) {
      // Unsolicited program output is not the link's: dropped.
    }
    if (std::optional<Reply> reply = parser_.NextReply()) return std::move(*reply);
    if (parser_.failed()) return R::Problem(Fail("bad reply: " + parser_.failure()));
    pollfd p{fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, PollMillisecondsLeft(deadline));
    if (rc == 0) return R::Problem(Fail("no reply within the timeout"));
    if (rc < 0 && errno != EINTR) {
      return R::Problem(Fail(std::string("poll: ") + std::strerror(errno)));
    }
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n == 0) return R::Problem(Fail("the controller closed the connection"));
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return R::Problem(Fail(std::string("recv: ") + std::strerror(errno)));
    }
    parser_.Feed(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
  }
}

Result<Reply> CommandChannel::Exchange(std::string_view line, ReplyFormat format,
                                       double timeout_s) {
  using R = Result<Reply>;
  if (!open()) return R::Problem(Fail("not connected"));
  if (line.size() > kMaxCommandLineBytes) {
    return R::Problem("galil " + peer_ + ": command of " + std::to_string(line.size()) +
                      " characters; at most " + std::to_string(kMaxCommandLineBytes));
  }
  for (const char c : line) {
    if (c == '\r' || c == '\n' || c == ';' || static_cast<unsigned char>(c) > 0x7F) {
      return R::Problem("galil " + peer_ + ": a command is one line of 7-bit text without ';'");
    }
  }
  std::string bytes(line);
  bytes += '\r';
  parser_.Expect(format);
  if (Result<bool> sent = WriteAll(bytes, timeout_s); !sent.ok()) return R::Problem(sent.problem());
  return AwaitReply(timeout_s);
}

namespace {

/// "'CD 1,2,3,4' rejected: 6 Number out of range" (TC1 read after the '?').
std::string RejectedMessage(CommandChannel& channel, std::string_view line, double timeout_s) {
  const Result<Reply> tc = channel.Exchange("TC1", ReplyFormat::kErrorCode, timeout_s);
  // Built by appending (GCC 12 misreads "text" + std::string as an overlapping copy).
  std::string message = "'";
  message.append(line);
  message.append("' rejected: ");
  if (!tc.ok()) {
    message.append("(TC1 failed: ").append(tc.problem()).append(")");
  } else if (tc.value().kind == Reply::Kind::kErrorCode) {
    message.append(std::to_string(tc.value().error_code)).append(" ").append(tc.value().text);
  } else {
    message.append("(TC1 gave no code: '").append(tc.value().text.substr(0, 40)).append("')");
  }
  return message;
}

}  // namespace

Result<bool> CommandChannel::Command(std::string_view line, double timeout_s) {
  using R = Result<bool>;
  Result<Reply> reply = Exchange(line, ReplyFormat::kText, timeout_s);
  if (!reply.ok()) return R::Problem(reply.problem());
  switch (reply.value().kind) {
    case Reply::Kind::kAcknowledged:
      return true;
    case Reply::Kind::kRejected:
      return R::Problem("galil " + peer_ + ": " + RejectedMessage(*this, line, timeout_s));
    default:
      return R::Problem("galil " + peer_ + ": '" + std::string(line) +
                        "' returned a value where ':' was expected");
  }
}

Result<std::string> CommandChannel::Query(std::string_view line, double timeout_s) {
  using R = Result<std::string>;
  Result<Reply> reply = Exchange(line, ReplyFormat::kText, timeout_s);
  if (!reply.ok()) return R::Problem(reply.problem());
  switch (reply.value().kind) {
    case Reply::Kind::kValue:
      return std::move(reply.value().text);
    case Reply::Kind::kRejected:
      return R::Problem("galil " + peer_ + ": " + RejectedMessage(*this, line, timeout_s));
    default:
      return R::Problem("galil " + peer_ + ": '" + std::string(line) + "' returned no value");
  }
}

Result<bool> CommandChannel::SendUncounted(std::string_view bytes, double timeout_s) {
  using R = Result<bool>;
  if (!open()) return R::Problem(Fail("not connected"));
  std::string all(bytes);
  all += kSentinelQuery;
  all += '\r';
  if (Result<bool> sent = WriteAll(all, timeout_s); !sent.ok()) return sent;
  // Replies are read one at a time until the sentinel's value; a '?' on the way is the
  // download's rejection. Their number is not known, so one text reply is declared only
  // while none is outstanding: replies that complete beyond it are read undeclared (as
  // text), and none is left declared once the sentinel's has come. (Declaring one per
  // reply taken would leave a declaration behind for every reply that came in the same
  // chunk as another, and every later reply would be read in the format declared for an
  // earlier one.)
  bool rejected = false;
  for (int replies = 0; replies < static_cast<int>(ReplyParser::kMaxQueuedReplies); ++replies) {
    std::optional<Reply> reply = parser_.NextReply();
    if (!reply) {
      if (parser_.outstanding() == 0) parser_.Expect(ReplyFormat::kText);
      Result<Reply> awaited = AwaitReply(timeout_s);
      if (!awaited.ok()) return R::Problem(awaited.problem());
      reply = std::move(awaited.value());
    }
    if (IsSentinel(*reply)) {
      if (rejected) return R::Problem("galil " + peer_ + ": the download was rejected");
      return true;
    }
    rejected = rejected || reply->kind == Reply::Kind::kRejected;
  }
  return R::Problem(Fail("no end to the download's replies"));
}

}  // namespace kurmet::galil
