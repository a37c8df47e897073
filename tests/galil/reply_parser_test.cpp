// The command channel's reply framing (galil/reply_parser.hpp): the protocol brief's
// conformance cases that concern parsing replies (shared/research/galil.md §6), a stream of
// every kind of reply split at every byte boundary, and the bounds.
#include "galil/reply_parser.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "galil/data_record.hpp"
#include "galil/number_format.hpp"

namespace kurmet::galil {
namespace {

bool SameReply(const Reply& a, const Reply& b) {
  return a.kind == b.kind && a.text == b.text && a.error_code == b.error_code &&
         a.record == b.record;
}

/// Everything a parser produced from a stream.
struct ParsedStream {
  std::vector<Reply> replies;
  std::vector<std::string> unsolicited;
  std::string failure;
};

bool SameStream(const ParsedStream& a, const ParsedStream& b) {
  if (a.replies.size() != b.replies.size() || a.unsolicited != b.unsolicited ||
      a.failure != b.failure) {
    return false;
  }
  for (std::size_t i = 0; i < a.replies.size(); ++i) {
    if (!SameReply(a.replies[i], b.replies[i])) return false;
  }
  return true;
}

void Drain(ReplyParser& parser, ParsedStream& out) {
  while (auto r = parser.NextReply()) out.replies.push_back(std::move(*r));
  while (auto u = parser.NextUnsolicited()) out.unsolicited.push_back(std::move(*u));
  out.failure = parser.failure();
}

/// The stream parsed in pieces that end at each of cuts (increasing byte offsets).
ParsedStream ParseInPieces(const std::vector<ReplyFormat>& formats, const std::string& stream,
                           const std::vector<std::size_t>& cuts) {
  ReplyParser parser;
  for (ReplyFormat f : formats) parser.Expect(f);
  ParsedStream out;
  std::size_t from = 0;
  for (std::size_t cut : cuts) {
    parser.Feed(std::string_view(stream).substr(from, cut - from));
    Drain(parser, out);  // taking replies between pieces must not change them
    from = cut;
  }
  parser.Feed(std::string_view(stream).substr(from));
  Drain(parser, out);
  return out;
}

/// One reply of the parser fed text whose reply format is format.
Reply OnlyReply(const std::string& bytes, ReplyFormat format = ReplyFormat::kText) {
  ReplyParser parser;
  parser.Expect(format);
  parser.Feed(bytes);
  EXPECT_FALSE(parser.failed()) << parser.failure();
  std::optional<Reply> r = parser.NextReply();
  EXPECT_TRUE(r.has_value()) << "no reply from '" << bytes << "'";
  EXPECT_FALSE(parser.NextReply().has_value()) << "more than one reply from '" << bytes << "'";
  EXPECT_EQ(parser.outstanding(), 0u);
  return r.value_or(Reply{});
}

std::string RecordBytesAsText(const DataRecord& record) {
  const auto bytes = EncodeDataRecord(record);
  return std::string(bytes.begin(), bytes.end());
}

/// A record whose bytes hold ':' and '?' and CR LF, so that a reader scanning for
/// terminators would cut it short.
DataRecord RecordFullOfTerminators() {
  DataRecord r;
  r.sample_number = 0x3A3F;  // ':' '?' little-endian: '?' then ':'
  r.error_code = ':';
  r.contour_buffer_free = 0x0A0D;  // "\r\n"
  r.axes[0].motor_counts = 0x3A0A0D3A;
  r.axes[1].aux_counts = -2000;
  r.axes[3].user_variable = 0x3F3F3F3F;
  return r;
}

// §6 case 1: SH ABCD -> ':' alone.
TEST(ReplyParserConformance, Case1AcknowledgementIsOneColon) {
  EXPECT_EQ(OnlyReply(":").kind, Reply::Kind::kAcknowledged);
}

// §6 cases 2 and 3: a rejected command is '?' alone; TC1 then gives the code and its text
// (padded or not), and "0" once the latch is cleared.
TEST(ReplyParserConformance, Cases2And3RejectedThenTc1) {
  EXPECT_EQ(OnlyReply("?").kind, Reply::Kind::kRejected);
  for (const std::string tc1 : {"1 Unrecognized command\r\n:", "  1   Unrecognized command  \r\n:",
                                "1\tUnrecognized command\r\n:"}) {
    const Reply r = OnlyReply(tc1, ReplyFormat::kErrorCode);
    EXPECT_EQ(r.kind, Reply::Kind::kErrorCode);
    EXPECT_EQ(r.error_code, 1);
    EXPECT_EQ(r.text, "Unrecognized command");
  }
  for (const std::string cleared : {"0\r\n:", " 0\r\n:", "0 \r\n:"}) {
    const Reply r = OnlyReply(cleared, ReplyFormat::kErrorCode);
    EXPECT_EQ(r.kind, Reply::Kind::kErrorCode);
    EXPECT_EQ(r.error_code, 0);
    EXPECT_EQ(r.text, "");
  }
}

// §6 case 4: one terminator per sub-command, in one TCP segment.
TEST(ReplyParserConformance, Case4TwoSubCommandsTwoColons) {
  ReplyParser parser;
  parser.Expect(ReplyFormat::kText);
  parser.Expect(ReplyFormat::kText);
  parser.Feed("::");
  ASSERT_EQ(parser.NextReply().value_or(Reply{Reply::Kind::kRejected, {}, 0, {}}).kind,
            Reply::Kind::kAcknowledged);
  ASSERT_EQ(parser.NextReply().value_or(Reply{Reply::Kind::kRejected, {}, 0, {}}).kind,
            Reply::Kind::kAcknowledged);
  EXPECT_FALSE(parser.NextReply().has_value());
  EXPECT_EQ(parser.outstanding(), 0u);
}

// §6 case 5: TPA is one integer, TP four separated by commas with optional spaces.
TEST(ReplyParserConformance, Case5TellPosition) {
  const Reply one = OnlyReply(" 1000\r\n:");
  ASSERT_EQ(one.kind, Reply::Kind::kValue);
  EXPECT_EQ(ParseGalilInteger(one.text).value(), 1000);
  EXPECT_EQ(ParseGalilInteger(OnlyReply("-2000\r\n:").text).value(), -2000);
  for (const std::string tp : {" 7, 14, 8, 20\r\n:", "7,14,8,20\r\n:", " 7 , 14 ,  8, 20\r\n:"}) {
    const Reply all = OnlyReply(tp);
    ASSERT_EQ(all.kind, Reply::Kind::kValue);
    const auto values = ParseGalilNumbers(all.text);
    ASSERT_TRUE(values.ok()) << values.problem();
    EXPECT_EQ(values.value(), (std::vector<double>{7, 14, 8, 20})) << tp;
  }
}

// §6 cases 6 and 7: KP ?,?,?,? (integers or with decimals, leading spaces).
TEST(ReplyParserConformance, Cases6And7GainQuery) {
  for (const std::string kp : {"12, 14, 8, 20\r\n:", " 12.0000, 14.0000, 8.0000, 20.0000\r\n:"}) {
    const auto values = ParseGalilNumbers(OnlyReply(kp).text);
    ASSERT_TRUE(values.ok()) << values.problem();
    EXPECT_EQ(values.value(), (std::vector<double>{12, 14, 8, 20}));
  }
  EXPECT_EQ(FormatAxisCommand(kProportionalGainArg, std::vector<double>{12, 14, 16, 20}).value(),
            "KP 12,14,16,20");
}

// §6 case 8: the '?' of an out-of-range KP, then TC1's code 6.
TEST(ReplyParserConformance, Case8OutOfRangeThenCode6) {
  ReplyParser parser;
  parser.Expect(ReplyFormat::kText);
  parser.Expect(ReplyFormat::kErrorCode);
  parser.Feed("?6 Number out of range\r\n:");
  EXPECT_EQ(parser.NextReply().value().kind, Reply::Kind::kRejected);
  const Reply tc1 = parser.NextReply().value();
  EXPECT_EQ(tc1.kind, Reply::Kind::kErrorCode);
  EXPECT_EQ(tc1.error_code, 6);
  EXPECT_EQ(tc1.text, "Number out of range");
}

// §6 cases 9, 11: ^R^V's model and firmware and WH's handle are value texts.
TEST(ReplyParserConformance, Cases9And11IdentityAndHandle) {
  const Reply id = OnlyReply("DMC4040 Rev 1.2f\r\n:");
  ASSERT_EQ(id.kind, Reply::Kind::kValue);
  EXPECT_EQ(id.text, "DMC4040 Rev 1.2f");
  EXPECT_EQ(id.text[5], '4');  // character 5, counted from 0: the number of axes
  EXPECT_EQ(OnlyReply("IHA\r\n:").text, "IHA");
}

// §6 case 10: QZ announces this layout's 226-byte record, and nothing else passes.
TEST(ReplyParserConformance, Case10RecordLayoutFromQz) {
  const auto qz = ParseGalilNumbers(OnlyReply("4, 52, 26, 36\r\n:").text);
  ASSERT_TRUE(qz.ok());
  const auto bytes = RecordBytesFromQz(qz.value());
  ASSERT_TRUE(bytes.ok()) << bytes.problem();
  EXPECT_EQ(bytes.value(), 226u);
  const std::vector<std::vector<double>> others = {
      {8, 52, 26, 36}, {4, 52, 26}, {4, 52, 26, 36, 1}, {4, 52, 24, 36}};
  for (const auto& other : others) {
    const auto rejected = RecordBytesFromQz(other);
    ASSERT_FALSE(rejected.ok());
    EXPECT_NE(rejected.problem().find("expected '4, 52, 26, 36'"), std::string::npos)
        << rejected.problem();
  }
}

// §6 case 12: QR's reply is 227 bytes: the 226-byte record (read by its length, whatever
// bytes it holds) and ':'.
TEST(ReplyParserConformance, Case12RecordReadByLength) {
  const DataRecord sent = RecordFullOfTerminators();
  const std::string wire = RecordBytesAsText(sent) + ":";
  ASSERT_EQ(wire.size(), 227u);
  const Reply r = OnlyReply(wire, ReplyFormat::kRecord);
  ASSERT_EQ(r.kind, Reply::Kind::kRecord);
  ASSERT_EQ(r.record.size(), 226u);
  EXPECT_EQ(r.record[0], 0x87);
  EXPECT_EQ(r.record[1], 0x0F);
  EXPECT_EQ(r.record[2], 0xE2);
  EXPECT_EQ(r.record[3], 0x00);
  const auto decoded = DecodeDataRecord(r.record);
  ASSERT_TRUE(decoded.ok()) << decoded.problem();
  EXPECT_EQ(decoded.value(), sent);
  // QR rejected: '?' alone.
  EXPECT_EQ(OnlyReply("?", ReplyFormat::kRecord).kind, Reply::Kind::kRejected);
}

// §6 cases 16, 17, 20, 21: MG's fixed-point values.
TEST(ReplyParserConformance, Cases16To21MessageValues) {
  EXPECT_EQ(ParseGalilNumber(OnlyReply(" 2.5000\r\n:").text).value(), 2.5);  // @AN[1]
  EXPECT_EQ(ParseGalilNumber(OnlyReply(" 1.0000\r\n:").text).value(), 1.0);  // @IN[2]
  EXPECT_EQ(ParseGalilNumber(OnlyReply("1\r\n:").text).value(), 1.0);
  EXPECT_EQ(ParseGalilInteger(OnlyReply(" 1000.0000\r\n:").text).value(), 1000);  // TM ?
  EXPECT_EQ(ParseGalilInteger(OnlyReply("1000\r\n:").text).value(), 1000);
  EXPECT_EQ(ParseGalilInteger(OnlyReply(" 511.0000\r\n:").text).value(), 511);  // _CM
  EXPECT_EQ(ParseGalilInteger(OnlyReply("511\r\n:").text).value(), 511);
}

// §6 case 28: unsolicited bytes (high bit set by CW 1) are taken out of the replies they
// arrive between or inside, and returned apart as lines.
TEST(ReplyParserConformance, Case28UnsolicitedKeptApart) {
  auto high = [](const std::string& text) {
    std::string out;
    for (char c : text) out += static_cast<char>(static_cast<unsigned char>(c) | 0x80);
    return out;
  };
  ReplyParser parser;
  parser.Expect(ReplyFormat::kText);
  parser.Expect(ReplyFormat::kText);
  parser.Feed(high("HEARTBEAT 1\r\n") + " 10" + high("WATCH") + "00\r\n" + high("DOG\r\n") + ":" +
              ":");
  const Reply value = parser.NextReply().value();
  EXPECT_EQ(value.kind, Reply::Kind::kValue);
  EXPECT_EQ(value.text, " 1000");
  EXPECT_EQ(parser.NextReply()->kind, Reply::Kind::kAcknowledged);
  EXPECT_EQ(parser.NextUnsolicited().value_or(""), "HEARTBEAT 1");
  EXPECT_EQ(parser.NextUnsolicited().value_or(""), "WATCHDOG");
  EXPECT_FALSE(parser.NextUnsolicited().has_value());
  EXPECT_FALSE(parser.failed());
}

// Terminators count only where a reply can end: ':' and '?' inside a value are text, and a
// multi-line reply keeps its inner line breaks.
TEST(ReplyParser, TerminatorsOnlyWhereAReplyEnds) {
  EXPECT_EQ(OnlyReply("a:b?c\r\n:").text, "a:b?c");
  EXPECT_EQ(OnlyReply("IHA TCP PORT 23\r\nIHB AVAILABLE\r\n:").text,
            "IHA TCP PORT 23\r\nIHB AVAILABLE");
  EXPECT_EQ(OnlyReply("\r\n:").text, "");
  EXPECT_EQ(OnlyReply("x\ry\n:z\r\n:").text, "x\ry\n:z");
}

// §6 case 30: a stream of every kind of reply parses the same whether it comes in one piece,
// byte by byte, split at any one byte boundary or, for its text part, at any two.
TEST(ReplyParser, EverySplitParsesTheSame) {
  const auto cw1 = [](const std::string& text) {
    std::string out;
    for (char c : text) out += static_cast<char>(static_cast<unsigned char>(c) | 0x80);
    return out;
  };
  std::vector<ReplyFormat> formats;
  std::string stream;
  auto add = [&](ReplyFormat f, const std::string& bytes) {
    formats.push_back(f);
    stream += bytes;
  };
  add(ReplyFormat::kText, ":");
  add(ReplyFormat::kText, "DMC4040 Rev 1.2f\r\n:");
  add(ReplyFormat::kText, " 7, 14, 8, 20\r\n:");
  add(ReplyFormat::kText, "?");
  add(ReplyFormat::kErrorCode, "  1 Unrecognized command\r\n:");
  add(ReplyFormat::kText, "::");
  formats.push_back(ReplyFormat::kText);
  add(ReplyFormat::kText, cw1("MG from #WATCH\r\n") + " 2.5" + cw1("x\r\n") + "000\r\n:");
  add(ReplyFormat::kText, "IHA TCP PORT 23 TO IP ADDRESS 10,0,0,1\r\nIHB AVAILABLE\r\n:");
  add(ReplyFormat::kText, "t=1:2?\r\n:");  // MG "t=1:2?"
  const std::size_t text_part = stream.size();
  const std::size_t text_replies = formats.size();
  add(ReplyFormat::kRecord, RecordBytesAsText(RecordFullOfTerminators()) + ":");
  add(ReplyFormat::kText, "?");
  add(ReplyFormat::kRecord, RecordBytesAsText(DataRecord{}) + ":");
  add(ReplyFormat::kErrorCode, "0\r\n:");
  add(ReplyFormat::kText, "4, 52, 26, 36\r\n:");

  const ParsedStream whole = ParseInPieces(formats, stream, {});
  ASSERT_EQ(whole.failure, "");
  ASSERT_EQ(whole.replies.size(), formats.size());
  EXPECT_EQ(whole.replies[4].error_code, 1);
  EXPECT_EQ(whole.replies[7].text, " 2.5000");
  EXPECT_EQ(whole.replies[9].text, "t=1:2?");
  EXPECT_EQ(whole.replies[10].kind, Reply::Kind::kRecord);
  EXPECT_EQ(whole.replies[12].record.size(), 226u);
  EXPECT_EQ(whole.unsolicited, (std::vector<std::string>{"MG from #WATCH", "x"}));

  std::vector<std::size_t> every_byte;
  for (std::size_t i = 1; i < stream.size(); ++i) every_byte.push_back(i);
  EXPECT_TRUE(SameStream(ParseInPieces(formats, stream, every_byte), whole));
  for (std::size_t i = 0; i <= stream.size(); ++i) {
    ASSERT_TRUE(SameStream(ParseInPieces(formats, stream, {i}), whole)) << "split at " << i;
  }
  const std::vector<ReplyFormat> text_formats(
      formats.begin(), formats.begin() + static_cast<std::ptrdiff_t>(text_replies));
  const std::string text_stream = stream.substr(0, text_part);
  const ParsedStream text_whole = ParseInPieces(text_formats, text_stream, {});
  for (std::size_t i = 0; i <= text_stream.size(); ++i) {
    for (std::size_t j = i; j <= text_stream.size(); ++j) {
      ASSERT_TRUE(SameStream(ParseInPieces(text_formats, text_stream, {i, j}), text_whole))
          << "split at " << i << " and " << j;
    }
  }
}

// A reply longer than the limit stops the parser (no unbounded growth); so do the other
// breaks of the framing. Reset starts afresh.
TEST(ReplyParser, BoundedAndFailsOnBrokenFraming) {
  {
    ReplyParser parser(16);
    parser.Feed(std::string(16, 'x'));
    EXPECT_FALSE(parser.failed());
    parser.Feed("y");
    ASSERT_TRUE(parser.failed());
    EXPECT_NE(parser.failure().find("longer than 16 bytes"), std::string::npos) << parser.failure();
    parser.Feed("\r\n:");  // ignored once failed
    EXPECT_FALSE(parser.NextReply().has_value());
    parser.Reset();
    parser.Feed(":");
    EXPECT_FALSE(parser.failed());
    EXPECT_EQ(parser.NextReply()->kind, Reply::Kind::kAcknowledged);
  }
  {
    ReplyParser parser;
    parser.Feed(std::string(ReplyParser::kMaxReplyBytes + 1, '7'));
    EXPECT_TRUE(parser.failed());
  }
  {
    ReplyParser parser(16);
    parser.Feed(std::string(17, static_cast<char>(0xC1)));  // an unsolicited line too long
    EXPECT_TRUE(parser.failed());
  }
  auto failure_of = [](ReplyFormat format, const std::string& bytes) {
    ReplyParser parser;
    parser.Expect(format);
    parser.Feed(bytes);
    return parser.failure();
  };
  std::string huge_header = "\x87\x0F";
  huge_header += static_cast<char>(0xE8);  // 1000 bytes, little-endian
  huge_header += static_cast<char>(0x03);
  EXPECT_NE(failure_of(ReplyFormat::kRecord, huge_header).find("announcing 1000 bytes"),
            std::string::npos);
  std::string tiny_header = "\x87\x0F";
  tiny_header += static_cast<char>(0x02);
  tiny_header += static_cast<char>(0x00);
  EXPECT_NE(failure_of(ReplyFormat::kRecord, tiny_header), "");
  const std::string record = RecordBytesAsText(DataRecord{});
  EXPECT_NE(failure_of(ReplyFormat::kRecord, record + "\r").find("expected ':'"),
            std::string::npos);
  EXPECT_NE(failure_of(ReplyFormat::kRecord, "1000\r\n:").find("expected a data record"),
            std::string::npos);
  EXPECT_NE(failure_of(ReplyFormat::kErrorCode, "Unrecognized command\r\n:").find("TC1"),
            std::string::npos);
  EXPECT_NE(failure_of(ReplyFormat::kText, std::string(ReplyParser::kMaxQueuedReplies + 1, ':')),
            "");
}

TEST(ReplyParser, ErrorCodeReplyText) {
  const auto padded = ParseErrorCodeReply("  7  Command not valid while running  ");
  ASSERT_TRUE(padded.ok());
  EXPECT_EQ(padded.value().code, 7);
  EXPECT_EQ(padded.value().message, "Command not valid while running");
  EXPECT_EQ(ParseErrorCodeReply("123 TCP lost sync or timeout").value().code, 123);
  EXPECT_EQ(ParseErrorCodeReply("255").value().code, 255);
  for (const char* bad : {"", "   ", "256 too big", "12abc", "Unrecognized command", "-1 x"}) {
    EXPECT_FALSE(ParseErrorCodeReply(bad).ok()) << bad;
  }
}

}  // namespace
}  // namespace kurmet::galil
