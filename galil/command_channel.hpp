// The command channel to the controller (galil.md §1.1-§1.5, §4.3): one TCP connection
// (TCP_NODELAY so that each command goes out at once, SO_KEEPALIVE so that a dead peer is
// noticed), one command a line terminated by CR, each reply framed by ReplyParser and waited
// for within a timeout. Any failure (refused or lost connection, a reply not complete in
// time, broken framing) closes the channel: after it the stream cannot be trusted, and the
// link reconnects. Not thread-safe: the link's control thread owns it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "galil/reply_parser.hpp"
#include "galil/result.hpp"

namespace kurmet::galil {

/// The longest command line the link sends (galil.md §1.2: keep host lines within 80
/// characters; longer ones are truncated or rejected by some controllers).
inline constexpr std::size_t kMaxCommandLineBytes = 80;

class CommandChannel {
 public:
  CommandChannel() = default;
  ~CommandChannel();
  CommandChannel(const CommandChannel&) = delete;
  CommandChannel& operator=(const CommandChannel&) = delete;

  /// Connects to host:port within timeout_s, closing any connection first.
  Result<bool> Connect(const std::string& host, int port, double timeout_s);
  void Close();
  bool open() const { return fd_ >= 0; }

  /// Reads and drops whatever bytes arrive within quiet_s (galil.md §1.3: a controller may
  /// send a prompt on accept), so that the first reply read is the first command's.
  Result<bool> Drain(double quiet_s);

  /// Sends line + CR and returns its reply, read as format says. Only one command a line
  /// (no ';'), at most kMaxCommandLineBytes, 7-bit text without CR or LF.
  Result<Reply> Exchange(std::string_view line, ReplyFormat format, double timeout_s);

  /// A command that must be accepted (':'). A '?' is a problem naming the command and the
  /// controller's reason, read with TC1 (which also clears the latched code).
  Result<bool> Command(std::string_view line, double timeout_s);
  /// A command that returns a value: its text. '?' as Command().
  Result<std::string> Query(std::string_view line, double timeout_s);

  /// Sends raw bytes (a program download's body) and then a sentinel query, and drops every
  /// reply before the sentinel's: the controller's acknowledgements of a download are not
  /// counted (galil.md §4.2's "double acknowledge"), the sentinel's value ends them.
  Result<bool> SendUncounted(std::string_view bytes, double timeout_s);

 private:
  Result<bool> WriteAll(std::string_view bytes, double timeout_s);
  Result<Reply> AwaitReply(double timeout_s);
  std::string Fail(std::string why);

  int fd_ = -1;
  std::string peer_;  // host:port, for messages
  ReplyParser parser_;
};

}  // namespace kurmet::galil
