// The units behind the service's hardening: what an error quotes of a request
// (server/bounded_text.hpp, through server/status_details.hpp) and the token's file and
// comparison (server/call_auth.hpp).
#include <gtest/gtest.h>

#include "google/rpc/error_info.pb.h"
#include "server/bounded_text.hpp"
#include "server/call_auth.hpp"
#include "server/status_details.hpp"
#include "tests/server/security_support.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::server {
namespace {

// Whether text is valid UTF-8 (what a proto3 string must be): protobuf's own parser says.
bool IsValidUtf8(const std::string& text) {
  google::rpc::ErrorInfo info;
  info.set_reason(text);
  google::rpc::ErrorInfo back;
  return back.ParseFromString(info.SerializeAsString());
}

TEST(BoundedText, ShortNameKeepsTheFirst64BytesAndSaysHowLongTheNameWas) {
  const std::string name = "operations/" + std::string(20000, 'a');
  const std::string shown = ShortName(name);
  EXPECT_EQ(shown, name.substr(0, kNameShown) + "\u2026 (20011 bytes)");
  EXPECT_EQ(ShortName("operations/drop-1"), "operations/drop-1");
}

TEST(BoundedText, BoundedTextKeepsTheFieldFirstAndTheAllowedValuesLast) {
  const std::string problem =
      "spec.jump.launch: '" + std::string(20000, 'x') + "' is not one of drop, ground, hopping";
  const std::string shown = BoundedText(problem, 200);
  EXPECT_LE(shown.size(), 200u);
  EXPECT_EQ(shown.rfind("spec.jump.launch: 'xxx", 0), 0u) << shown;
  EXPECT_NE(shown.find("(" + std::to_string(problem.size()) + " bytes)"), std::string::npos)
      << shown;
  EXPECT_TRUE(shown.ends_with("is not one of drop, ground, hopping")) << shown;
  EXPECT_EQ(BoundedText("short enough", 200), "short enough");
}

TEST(BoundedText, ControlBytesAndInvalidUtf8AreEscapedValidUtf8Kept) {
  EXPECT_EQ(Printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(Printable("\xff\xfe/x"), "\\xFF\\xFE/x");
  EXPECT_EQ(Printable("\xc3("), "\\xC3(");                  // a lead byte without its continuation
  EXPECT_EQ(Printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");  // a surrogate
  EXPECT_EQ(Printable("line\n\ttab \x1b[31m"), "line\n\ttab \\x1B[31m");
  EXPECT_EQ(Printable("h\xc3\xb6he \xe2\x80\xa6 \xf0\x9f\xa4\x96"),
            "h\xc3\xb6he \xe2\x80\xa6 \xf0\x9f\xa4\x96");
  // A cut never splits a character: 2-byte characters cut at an odd byte count.
  std::string umlauts;
  for (int i = 0; i < 1000; ++i) umlauts += "\xc3\xb6";
  EXPECT_TRUE(IsValidUtf8(ShortName(umlauts, 65)));
  EXPECT_TRUE(IsValidUtf8(BoundedText(umlauts, 301)));
  EXPECT_TRUE(IsValidUtf8(BoundedText(std::string(5000, '\xff'), 301)));
}

TEST(BoundedText, EveryErrorIsBoundedWhateverItQuotes) {
  const std::string huge(20000, '\xe2');  // invalid UTF-8 too: each byte escaped to 4
  const grpc::Status status = ToGrpcStatus(
      ServiceError{grpc::StatusCode::INVALID_ARGUMENT, "R", "x: " + huge, {{"field", huge}}});
  EXPECT_LE(status.error_message().size(), kMessageLimit);
  google::rpc::Status details;
  ASSERT_TRUE(details.ParseFromString(status.error_details()));
  EXPECT_EQ(details.message(), status.error_message());
  google::rpc::ErrorInfo info;
  ASSERT_TRUE(details.details(0).UnpackTo(&info));
  EXPECT_LE(info.metadata().at("field").size(), kMetadataLimit);
  // grpc-message and grpc-status-details-bin together stay far below gRPC's 8 KiB.
  EXPECT_LT(3 * status.error_message().size() + 4 * status.error_details().size() / 3, 6000u);
}

TEST(BoundedText, ManyProblemsMakeOneShortMessageThatCountsThem) {
  std::vector<std::string> problems;
  for (int i = 0; i < 200000; ++i) {
    problems.push_back("spec.hop.segments[" + std::to_string(i) +
                       "].height_m: nan is outside the allowed range [0.3, 0.8] m");
  }
  const auto error = InvalidArgumentFromProblems(problems);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->metadata.at("field"), "spec.hop.segments[0].height_m");
  EXPECT_TRUE(error->metadata.at("fields").ends_with(",..."));
  EXPECT_NE(error->message.find(" more problems"), std::string::npos);
  const grpc::Status status = ToGrpcStatus(*error);
  EXPECT_LE(status.error_message().size(), kMessageLimit);
  EXPECT_TRUE(status.error_message().ends_with(" more problems")) << status.error_message();
}

TEST(CallAuth, ConstantTimeEqualsComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("token", "token"));
  EXPECT_FALSE(ConstantTimeEquals("token", "tokem"));
  EXPECT_FALSE(ConstantTimeEquals("tok", "token"));
  EXPECT_FALSE(ConstantTimeEquals("token-and-more", "token"));
  EXPECT_FALSE(ConstantTimeEquals("", "token"));
  EXPECT_FALSE(ConstantTimeEquals(std::string("token\0", 6), "token"));
}

TEST(CallAuth, TheTokenFileIsTrimmedAndAnEmptyOrUnreadableOneNamed) {
  const auto dir = testing::MakeTemporaryDirectory("token-file");
  EXPECT_EQ(ReadTokenFile(testing::WriteFile(dir / "a", "\n  abc-123\r\n\n")), "abc-123");
  const auto expect_named = [](const std::filesystem::path& path, const std::string& why) {
    try {
      ReadTokenFile(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path.string() + ": " + why), std::string::npos)
          << e.what();
    }
  };
  expect_named(testing::WriteFile(dir / "empty", ""), "empty");
  expect_named(testing::WriteFile(dir / "blank", " \n\t "), "empty");
  expect_named(testing::WriteFile(dir / "two", "two words"), "the token must be printable");
  expect_named(testing::WriteFile(dir / "nul", std::string("ab\0cd", 5)),
               "the token must be printable");
  expect_named(dir / "missing", "cannot be read");
  expect_named(testing::WriteFile(dir / "huge", std::string(5000, 'a')), "larger than");
  EXPECT_FALSE(ReadableByOthers(dir / "a"));  // WriteFile makes mode 600
  std::filesystem::permissions(dir / "a", std::filesystem::perms::others_read,
                               std::filesystem::perm_options::add);
  EXPECT_TRUE(ReadableByOthers(dir / "a"));
}

}  // namespace
}  // namespace kurmet::server
