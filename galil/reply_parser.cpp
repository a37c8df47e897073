#include "galil/reply_parser.hpp"

#include <utility>

#include "galil/data_record.hpp"

namespace kurmet::galil {
namespace {

constexpr std::uint8_t kUnsolicitedBit = 0x80;
constexpr int kMaxErrorCode = 255;

bool IsReplySpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

bool EndsWithCrLf(std::string_view text) {
  return text.size() >= 2 && text[text.size() - 2] == '\r' && text.back() == '\n';
}

std::string ByteText(std::uint8_t b) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "0x";
  out += kHex[b >> 4];
  out += kHex[b & 0xF];
  if (b >= 0x20 && b < 0x7F) out += std::string(" '") + static_cast<char>(b) + "'";
  return out;
}

}  // namespace

Result<ErrorCode> ParseErrorCodeReply(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size() && IsReplySpace(text[i])) ++i;
  const std::size_t digits_start = i;
  int code = 0;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
    code = code * 10 + (text[i] - '0');
    if (code > kMaxErrorCode) {
      return Result<ErrorCode>::Problem("TC1 reply: error code above " +
                                        std::to_string(kMaxErrorCode));
    }
  }
  if (i == digits_start) return Result<ErrorCode>::Problem("TC1 reply: no error code");
  if (i < text.size() && !IsReplySpace(text[i])) {
    return Result<ErrorCode>::Problem("TC1 reply: text right after the error code");
  }
  while (i < text.size() && IsReplySpace(text[i])) ++i;
  std::size_t end = text.size();
  while (end > i && IsReplySpace(text[end - 1])) --end;
  return ErrorCode{code, std::string(text.substr(i, end - i))};
}

ReplyParser::ReplyParser(std::size_t max_reply_bytes) : max_reply_bytes_(max_reply_bytes) {}

void ReplyParser::Expect(ReplyFormat format) {
  if (failed()) return;
  if (expected_.size() >= kMaxQueuedReplies) {
    Fail("more than " + std::to_string(kMaxQueuedReplies) + " replies outstanding");
    return;
  }
  expected_.push_back(format);
}

void ReplyParser::Feed(std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) {
    if (failed()) return;
    Take(b);
  }
}

void ReplyParser::Feed(std::string_view bytes) {
  for (char c : bytes) {
    if (failed()) return;
    Take(static_cast<std::uint8_t>(c));
  }
}

std::optional<Reply> ReplyParser::NextReply() {
  if (replies_.empty()) return std::nullopt;
  Reply r = std::move(replies_.front());
  replies_.pop_front();
  return r;
}

std::optional<std::string> ReplyParser::NextUnsolicited() {
  if (unsolicited_lines_.empty()) return std::nullopt;
  std::string line = std::move(unsolicited_lines_.front());
  unsolicited_lines_.pop_front();
  return line;
}

void ReplyParser::Reset() {
  expected_.clear();
  state_ = State::kBetween;
  text_.clear();
  record_.clear();
  record_bytes_ = 0;
  unsolicited_.clear();
  replies_.clear();
  unsolicited_lines_.clear();
  failure_.clear();
}

ReplyFormat ReplyParser::NextFormat() const {
  return expected_.empty() ? ReplyFormat::kText : expected_.front();
}

void ReplyParser::Take(std::uint8_t b) {
  switch (state_) {
    case State::kBetween:
      if (NextFormat() == ReplyFormat::kRecord) {
        if (b == '?') {
          Complete({Reply::Kind::kRejected, {}, 0, {}});
        } else if ((b & kUnsolicitedBit) != 0) {
          state_ = State::kRecord;
          TakeRecordByte(b);
        } else {
          Fail("expected a data record, got " + ByteText(b));
        }
      } else if ((b & kUnsolicitedBit) != 0) {
        TakeUnsolicited(b);
      } else if (b == ':') {
        Complete({Reply::Kind::kAcknowledged, {}, 0, {}});
      } else if (b == '?') {
        Complete({Reply::Kind::kRejected, {}, 0, {}});
      } else {
        state_ = State::kText;
        text_.push_back(static_cast<char>(b));
      }
      return;
    case State::kText:
      if ((b & kUnsolicitedBit) != 0) {
        TakeUnsolicited(b);
      } else if (b == ':' && EndsWithCrLf(text_)) {
        CompleteText();
      } else if (text_.size() >= max_reply_bytes_) {
        Fail("a reply longer than " + std::to_string(max_reply_bytes_) + " bytes");
      } else {
        text_.push_back(static_cast<char>(b));
      }
      return;
    case State::kRecord:
      TakeRecordByte(b);
      return;
    case State::kRecordEnd:
      if (b != ':') {
        Fail("a data record followed by " + ByteText(b) + ", expected ':'");
        return;
      }
      Complete({Reply::Kind::kRecord, {}, 0, std::move(record_)});
      record_.clear();
      record_bytes_ = 0;
      return;
  }
}

void ReplyParser::TakeRecordByte(std::uint8_t b) {
  record_.push_back(b);
  if (record_.size() == kRecordHeaderBytes) {
    record_bytes_ = static_cast<std::size_t>(record_[2] | record_[3] << 8);
    if (record_bytes_ <= kRecordHeaderBytes || record_bytes_ > kMaxRecordBytes) {
      Fail("a data record header announcing " + std::to_string(record_bytes_) + " bytes (at most " +
           std::to_string(kMaxRecordBytes) + ")");
      return;
    }
  }
  if (record_bytes_ != 0 && record_.size() == record_bytes_) state_ = State::kRecordEnd;
}

void ReplyParser::TakeUnsolicited(std::uint8_t b) {
  unsolicited_.push_back(static_cast<char>(b & ~kUnsolicitedBit));
  if (EndsWithCrLf(unsolicited_)) {
    if (unsolicited_lines_.size() >= kMaxQueuedReplies) {
      Fail("more than " + std::to_string(kMaxQueuedReplies) + " unsolicited lines not taken");
      return;
    }
    unsolicited_.resize(unsolicited_.size() - 2);
    unsolicited_lines_.push_back(std::move(unsolicited_));
    unsolicited_.clear();
  } else if (unsolicited_.size() > max_reply_bytes_) {
    Fail("an unsolicited line longer than " + std::to_string(max_reply_bytes_) + " bytes");
  }
}

void ReplyParser::CompleteText() {
  std::string text = std::move(text_);
  text_.clear();
  text.resize(text.size() - 2);  // the "\r\n" before ':'
  if (NextFormat() != ReplyFormat::kErrorCode) {
    Complete({Reply::Kind::kValue, std::move(text), 0, {}});
    return;
  }
  Result<ErrorCode> decoded = ParseErrorCodeReply(text);
  if (!decoded.ok()) {
    Fail(decoded.problem());
    return;
  }
  Complete({Reply::Kind::kErrorCode, std::move(decoded.value().message), decoded.value().code, {}});
}

void ReplyParser::Complete(Reply reply) {
  state_ = State::kBetween;
  if (replies_.size() >= kMaxQueuedReplies) {
    Fail("more than " + std::to_string(kMaxQueuedReplies) + " replies not taken");
    return;
  }
  if (!expected_.empty()) expected_.pop_front();
  replies_.push_back(std::move(reply));
}

void ReplyParser::Fail(std::string why) {
  failure_ = std::move(why);
  state_ = State::kBetween;
  text_.clear();
  record_.clear();
  record_bytes_ = 0;
  unsolicited_.clear();
}

}  // namespace kurmet::galil
