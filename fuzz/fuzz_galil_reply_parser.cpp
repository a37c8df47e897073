// The Galil reply parser (galil/reply_parser.hpp) on any bytes, with any declarations: it
// never crashes, stays bounded, and parses the same whatever the TCP chunks (the input fed
// whole, byte by byte and in chunks the input chooses gives the same replies, unsolicited
// lines and failure).
//
// Input: byte 0's low bits choose how many replies are declared and byte 1.. their formats
// (two bits each); the rest is the stream.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "galil/reply_parser.hpp"

namespace {

using kurmet::galil::Reply;
using kurmet::galil::ReplyFormat;
using kurmet::galil::ReplyParser;

struct Parsed {
  std::vector<Reply> replies;
  std::vector<std::string> unsolicited;
  std::string failure;
};

bool SameReply(const Reply& a, const Reply& b) {
  return a.kind == b.kind && a.text == b.text && a.error_code == b.error_code &&
         a.record == b.record;
}

// Feeds stream in chunks of chunk(i) bytes, then takes what queued. (Taking replies between
// chunks would make the queue's bound, kMaxQueuedReplies, depend on the chunks.)
template <class Chunk>
Parsed Parse(const std::vector<ReplyFormat>& formats, std::span<const std::uint8_t> stream,
             Chunk chunk) {
  ReplyParser parser;
  for (ReplyFormat f : formats) parser.Expect(f);
  Parsed parsed;
  for (std::size_t at = 0, i = 0; at < stream.size(); ++i) {
    const std::size_t n = std::min(stream.size() - at, chunk(i));
    parser.Feed(stream.subspan(at, n));
    at += n;
  }
  while (auto reply = parser.NextReply()) parsed.replies.push_back(*reply);
  while (auto line = parser.NextUnsolicited()) parsed.unsolicited.push_back(*line);
  parsed.failure = parser.failure();
  if (parsed.replies.size() > ReplyParser::kMaxQueuedReplies) std::abort();
  for (const Reply& r : parsed.replies) {
    if (r.text.size() > ReplyParser::kMaxReplyBytes) std::abort();
  }
  return parsed;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t declared = data[0] % 16;
  const std::size_t header = 1 + (declared + 3) / 4;  // two bits a declared format
  if (size < header) return 0;
  std::vector<ReplyFormat> formats;
  for (std::size_t i = 0; i < declared; ++i) {
    const int bits = (data[1 + i / 4] >> (2 * (i % 4))) & 3;
    formats.push_back(bits == 1   ? ReplyFormat::kErrorCode
                      : bits == 2 ? ReplyFormat::kRecord
                                  : ReplyFormat::kText);
  }
  const std::span<const std::uint8_t> stream(data + header, size - header);

  const Parsed whole = Parse(formats, stream, [&](std::size_t) { return stream.size(); });
  const Parsed bytes = Parse(formats, stream, [](std::size_t) { return std::size_t{1}; });
  const Parsed chunks =
      Parse(formats, stream, [&](std::size_t i) { return std::size_t{1} + data[i % size] % 64; });
  for (const Parsed* other : {&bytes, &chunks}) {
    if (other->failure.empty() != whole.failure.empty()) std::abort();
    if (other->unsolicited != whole.unsolicited) std::abort();
    if (other->replies.size() != whole.replies.size()) std::abort();
    for (std::size_t i = 0; i < whole.replies.size(); ++i) {
      if (!SameReply(other->replies[i], whole.replies[i])) std::abort();
    }
  }
  return 0;
}
