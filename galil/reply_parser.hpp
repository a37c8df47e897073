// The command channel's replies (galil.md §1.3, §1.5, §1.6, §2.6), taken from the TCP stream
// as its bytes arrive: TCP delivers them in arbitrary chunks, so the parser keeps what it
// has of the reply in progress, and bytes split at any boundary give the same replies.
//
// Every command gets one reply: ':' alone (accepted), text then "\r\n:" (a value; multi-line
// replies keep their inner "\r\n"), or '?' alone (rejected: TC1 then says why, "<code>
// <text>\r\n:"). QR's reply is a binary data record and then ':'; the binary may hold any
// byte, ':' and '?' included, so it is read by the length its header gives, and the parser
// must be told which replies are records: the caller declares, command by command, the
// format it expects (Expect), and an undeclared reply is read as text.
//
// The terminators are recognised only where a reply can end: ':' or '?' as the first byte
// of a reply, and ':' right after "\r\n". A ':' or '?' inside a value (MG "a:b?") is text.
//
// Unsolicited output of an embedded program (MG, a program's error) is told apart by its
// high bit, which `CW 1` sets on every such byte (solicited replies are 7-bit ASCII): those
// bytes are taken out wherever they arrive between or inside text replies, their high bit
// cleared, and returned separately as lines (without their "\r\n"). Inside a binary record
// they cannot be told apart, so a link that reads QR on this channel routes unsolicited
// output to another handle (`CF`); a high-bit byte where a record is expected is read as the
// record's first byte.
//
// Bounded: a text reply or unsolicited line longer than the parser's limit, a record whose
// header announces more than kMaxRecordBytes, or more replies queued than
// kMaxQueuedReplies, is a failure, as is any other break of the framing. After a failure the
// stream can no longer be trusted: the parser ignores further bytes until Reset() (the link
// reconnects).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "galil/result.hpp"

namespace kurmet::galil {

/// What the caller expects a command's reply to be.
enum class ReplyFormat {
  kText,       // any command but the two below: ':', text then "\r\n:", or '?'
  kErrorCode,  // TC1: its text is decoded to a code and a message
  kRecord,     // QR: a data record read by its length, then ':'
};

struct Reply {
  enum class Kind {
    kAcknowledged,  // ':' alone: accepted, nothing to return
    kValue,         // text: what came before "\r\n:"
    kRejected,      // '?': the command was rejected (ask TC1 why)
    kErrorCode,     // TC1's reply: error_code and its message in text
    kRecord,        // a data record: its bytes in record, without the ':'
  };
  Kind kind = Kind::kAcknowledged;
  std::string text;
  int error_code = 0;
  std::vector<std::uint8_t> record;
};

/// TC1's text decoded: "1 Unrecognized command", "  7  Command not valid while running",
/// "0" (no error latched).
struct ErrorCode {
  int code = 0;  // 0-255, as the data record's error byte holds it
  std::string message;
};

/// The code (decimal digits, after optional spaces) and the message after the spaces that
/// follow it, trailing spaces dropped. No digits, a code above 255 or text glued to the
/// digits is a problem.
Result<ErrorCode> ParseErrorCodeReply(std::string_view text);

class ReplyParser {
 public:
  /// The longest text reply or unsolicited line kept (TH's listing of eight handles is about
  /// 600 bytes).
  static constexpr std::size_t kMaxReplyBytes = 2048;
  /// The most complete replies (and, apart, unsolicited lines) held for the caller.
  static constexpr std::size_t kMaxQueuedReplies = 256;

  explicit ReplyParser(std::size_t max_reply_bytes = kMaxReplyBytes);

  /// Declares the format of the next reply not yet declared (one per command sent, in order;
  /// each ';'-separated command of a line has its own reply).
  void Expect(ReplyFormat format);
  /// Takes the bytes received; complete replies and unsolicited lines queue up.
  void Feed(std::span<const std::uint8_t> bytes);
  void Feed(std::string_view bytes);

  /// The oldest complete reply not yet taken, if any.
  std::optional<Reply> NextReply();
  /// The oldest complete unsolicited line not yet taken, if any.
  std::optional<std::string> NextUnsolicited();

  /// Whether the framing broke (failure() says how); bytes are then ignored.
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }
  /// Declared replies not yet complete.
  std::size_t outstanding() const { return expected_.size(); }
  /// Forgets everything: declarations, partial and queued replies, the failure.
  void Reset();

 private:
  enum class State { kBetween, kText, kRecord, kRecordEnd };

  void Take(std::uint8_t byte);
  void TakeUnsolicited(std::uint8_t byte);
  void TakeRecordByte(std::uint8_t byte);
  void Complete(Reply reply);
  void CompleteText();
  void Fail(std::string why);
  ReplyFormat NextFormat() const;

  std::size_t max_reply_bytes_;
  std::deque<ReplyFormat> expected_;
  State state_ = State::kBetween;
  std::string text_;                  // the text reply in progress
  std::vector<std::uint8_t> record_;  // the record in progress
  std::size_t record_bytes_ = 0;      // its length, once its header is in
  std::string unsolicited_;           // the unsolicited line in progress
  std::deque<Reply> replies_;
  std::deque<std::string> unsolicited_lines_;
  std::string failure_;
};

}  // namespace kurmet::galil
