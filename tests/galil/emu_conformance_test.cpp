// The conformance cases of shared/research/galil.md §6 that the controller core shows without
// sockets (the socket-level ones are in emu_server_test.cpp), each checked against the
// brief's bytes or shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "galil/number_format.hpp"
#include "tests/galil/emu_test_support.hpp"

namespace kurmet::galil::emu {
namespace {

using testing::Emulator;

bool Matches(const std::string& text, const char* pattern) {
  return std::regex_search(text, std::regex(pattern));
}

TEST(EmuConformance, Case1ServoHereIsOneColon) {
  Emulator emu;
  EXPECT_EQ(emu("SH ABCD"), ":");
}

TEST(EmuConformance, Cases2And3LowerCaseRejectedAndTcLatchClears) {
  Emulator emu;
  EXPECT_EQ(emu("bg"), "?");
  EXPECT_TRUE(Matches(emu("TC1"), R"(^\s*1\s+Unrecognized command\r\n:$)"));
  EXPECT_TRUE(Matches(emu("TC1"), R"(^\s*0\b.*\r\n:$)"));
  EXPECT_EQ(emu("BG"), "?");  // not in the emulated subset: TC 1 too
  EXPECT_EQ(emu("TC"), "1\r\n:");
}

TEST(EmuConformance, Case4OneTerminatorPerSubCommand) {
  Emulator emu;
  EXPECT_EQ(emu("SHA;SHB"), "::");
  EXPECT_EQ(emu("SHA;bg;SHB"), ":?:");
  EXPECT_EQ(emu("MG \"a;b\";SHA"), "a;b\r\n::");  // ';' inside quotes is text
}

TEST(EmuConformance, Case5TellPosition) {
  Emulator emu;
  EXPECT_TRUE(Matches(emu("TPA"), R"(^\s*-?\d+\r\n:$)"));
  EXPECT_TRUE(Matches(emu("TP"), R"(^\s*-?\d+\s*,\s*-?\d+\s*,\s*-?\d+\s*,\s*-?\d+\r\n:$)"));
}

TEST(EmuConformance, Cases6And7GainsSetAndQueriedPositionally) {
  Emulator emu;
  EXPECT_EQ(emu("KP 12,14,16,20"), ":");
  EXPECT_EQ(emu("KP ?,?,?,?"), "12, 14, 16, 20\r\n:");
  EXPECT_EQ(emu("KP ,,8"), ":");
  EXPECT_EQ(emu("KP ?,?,?,?"), "12, 14, 8, 20\r\n:");
  EXPECT_EQ(emu("KPB=3.5"), ":");  // the single-axis form
  EXPECT_EQ(emu("KP ?,?"), "12, 3.5\r\n:");
  EXPECT_EQ(emu("TL 6,6,6,6"), ":");
  EXPECT_EQ(emu("TL ?,?"), "6.0000, 6.0000\r\n:");  // galil.md §2.3's TL ? shape
}

TEST(EmuConformance, Case8OutOfRangeIsCode6AndChangesNothing) {
  Emulator emu;
  EXPECT_EQ(emu("KP 12,14,16,20"), ":");
  EXPECT_EQ(emu("KP 2000"), "?");
  EXPECT_TRUE(Matches(emu("TC1"), R"(^\s*6\s+Number out of range\r\n:$)"));
  EXPECT_EQ(emu("KP 1,2,3,1024"), "?");  // one field out of range: none is kept
  EXPECT_EQ(emu("KP ?,?,?,?"), "12, 14, 16, 20\r\n:");
  EXPECT_EQ(emu("TK 10"), "?");  // TK's range is 0-9.99 V
  EXPECT_EQ(emu("DT 9"), "?");
  EXPECT_EQ(emu("DR 1,0"), "?");  // DR's least n is 2
}

TEST(EmuConformance, Case9Identity) {
  Emulator emu;
  const std::string reply = emu("\x12\x16");
  EXPECT_TRUE(Matches(reply, R"(^DMC4040 Rev [0-9.]+[a-z]*\r\n:$)")) << reply;
  EXPECT_EQ(reply[5], '4');  // EPICS' axis count
}

TEST(EmuConformance, Case10Qz) {
  Emulator emu;
  EXPECT_EQ(emu("QZ"), "4, 52, 26, 36\r\n:");
}

TEST(EmuConformance, Case11WhoAmIOverTcpAndUdp) {
  Emulator emu;
  EXPECT_EQ(emu("WH"), "IHA\r\n:");
  const int udp = *emu.controller->OpenHandle(HandleKind::kUdp, "127.0.0.1", 60000, 23);
  EXPECT_EQ(emu.controller->Execute(udp, "WH"), "IHB\r\n:");
}

TEST(EmuConformance, Case12QrIsTheRecordThenOneColon) {
  Emulator emu;
  const std::string reply = emu("QR");
  ASSERT_EQ(reply.size(), 227u);
  EXPECT_EQ(static_cast<unsigned char>(reply[0]), 0x87);
  EXPECT_EQ(static_cast<unsigned char>(reply[1]), 0x0F);
  EXPECT_EQ(static_cast<unsigned char>(reply[2]), 0xE2);
  EXPECT_EQ(static_cast<unsigned char>(reply[3]), 0x00);
  EXPECT_EQ(reply[226], ':');
  const std::vector<std::uint8_t> bytes(reply.begin(), reply.end() - 1);
  EXPECT_TRUE(DecodeDataRecord(bytes).ok());
}

TEST(EmuConformance, Case13MotorOffBit) {
  Emulator emu;
  EXPECT_EQ(emu("MO"), ":");
  const std::string off = emu("QR");
  for (int block : {82, 118, 154, 190}) EXPECT_EQ(off[block] & 1, 1) << block;
  EXPECT_EQ(emu("SH"), ":");
  const std::string on = emu("QR");
  for (int block : {82, 118, 154, 190}) EXPECT_EQ(on[block] & 1, 0) << block;
  EXPECT_EQ(emu.Mg("_MOA"), 0.0);
}

TEST(EmuConformance, Case14DefinePosition) {
  Emulator emu;
  EXPECT_EQ(emu("MO"), ":");
  EXPECT_EQ(emu("DP 1000,-2000,0,0"), ":");
  const DataRecord r = emu.Record();
  EXPECT_EQ(r.axes[0].motor_counts, 1000);
  EXPECT_EQ(r.axes[1].motor_counts, -2000);
  EXPECT_EQ(r.axes[2].motor_counts, 0);
  EXPECT_EQ(r.axes[0].reference_counts, 1000);
  EXPECT_TRUE(Matches(emu("TPA"), R"(^\s*1000\r\n:$)"));
  emu.Samples(5);  // held: the encoders stay where DP put them
  EXPECT_EQ(emu.Record().axes[1].motor_counts, -2000);
}

TEST(EmuConformance, Case21ContourModeEmptyBuffer) {
  Emulator emu;
  EXPECT_EQ(emu("SH"), ":");
  EXPECT_EQ(emu("CM ABCD"), ":");
  EXPECT_EQ(emu("MG _CM"), " 511.0000\r\n:");
  const std::string qr = emu("QR");
  EXPECT_EQ(static_cast<unsigned char>(qr[60]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(qr[61]), 0x01);
}

TEST(EmuConformance, Cases22And23PreloadPauseResume) {
  Emulator emu;
  EXPECT_EQ(emu("SH"), ":");
  EXPECT_EQ(emu("CM ABCD"), ":");
  EXPECT_EQ(emu("DT -1"), ":");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(emu("CD 10,20,-30,40=1"), ":");
  EXPECT_EQ(emu.Mg("_CM"), 506);
  const DataRecord before = emu.Record();
  emu.Samples(7);  // paused: nothing moves
  const DataRecord paused = emu.Record();
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(paused.axes[a].reference_counts, before.axes[a].reference_counts);
  }
  EXPECT_EQ(emu("DT 1"), ":");
  emu.Samples(10);  // five segments of 2^1 samples
  const DataRecord after = emu.Record();
  const int expected[4] = {50, 100, -150, 200};
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(after.axes[a].reference_counts - before.axes[a].reference_counts, expected[a]);
    EXPECT_TRUE(after.axes[a].status & kStatusContour);  // still in contour mode
    EXPECT_EQ(after.axes[a].stop_code, kStopContourRunning);
  }
  EXPECT_EQ(emu.Mg("_CM"), 511);
  emu.Samples(20);  // starved: the reference stays, no error latched (no TC 42)
  const DataRecord starved = emu.Record();
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(starved.axes[a].reference_counts, after.axes[a].reference_counts);
  }
  EXPECT_EQ(starved.error_code, 0);
}

TEST(EmuConformance, Case24TerminatorEndsContourThenCdIsRejected) {
  Emulator emu;
  EXPECT_EQ(emu("SH"), ":");
  EXPECT_EQ(emu("CM ABCD"), ":");
  EXPECT_EQ(emu("CD 4,4,4,4=2"), ":");
  EXPECT_EQ(emu("CD 0,0,0,0=0"), ":");
  EXPECT_EQ(emu("CD 1,1,1,1"), "?");  // after the terminator
  emu("TC1");
  emu.Samples(3);  // the segment runs 4 samples: still contouring
  EXPECT_TRUE(emu.Record().axes[0].status & kStatusContour);
  emu.Samples(1);
  const DataRecord done = emu.Record();
  for (int a = 0; a < 4; ++a) {
    EXPECT_FALSE(done.axes[a].status & kStatusContour);
    EXPECT_EQ(done.axes[a].stop_code, kStopContourStopped);
  }
  EXPECT_EQ(emu("CD 1,1,1,1"), "?");
  EXPECT_TRUE(Matches(emu("TC1"), R"(^8 )"));  // the emulator's documented code
}

TEST(EmuConformance, Case25CdWithoutSpaceIsAVariable) {
  Emulator emu;
  EXPECT_EQ(emu("SH"), ":");
  EXPECT_EQ(emu("CM ABCD"), ":");
  EXPECT_EQ(emu("CD0=0"), ":");
  emu.Samples(2);
  EXPECT_TRUE(emu.Record().axes[0].status & kStatusContour);
  EXPECT_EQ(emu("MG CD0"), " 0.0000\r\n:");
}

TEST(EmuConformance, Case26CdToAFullBufferIsRejected) {
  Emulator emu;
  EXPECT_EQ(emu("SH"), ":");
  EXPECT_EQ(emu("CM ABCD"), ":");
  EXPECT_EQ(emu("DT -1"), ":");
  for (int i = 0; i < 511; ++i) ASSERT_EQ(emu("CD 1,1,1,1"), ":") << i;
  EXPECT_EQ(emu.Mg("_CM"), 0);
  EXPECT_EQ(emu("CD 1,1,1,1"), "?");
  EXPECT_TRUE(Matches(emu("TC1"), R"(^32 Segment buffer full)"));
}

TEST(EmuConformance, Case27RecordCarriesTheLatchedCode) {
  Emulator emu;
  EXPECT_EQ(emu("bg"), "?");
  EXPECT_EQ(emu("QR")[50], 1);
  emu("TC1");
  EXPECT_EQ(emu("QR")[50], 0);
}

TEST(EmuConformance, Case20SampleTime) {
  Emulator emu;
  EXPECT_EQ(emu("TM ?"), "1000\r\n:");
  EXPECT_DOUBLE_EQ(emu.controller->sample_s(), 1e-3 / 1.024);  // 1024 samples per second
  EXPECT_EQ(emu("TM 500"), ":");
  EXPECT_DOUBLE_EQ(emu.controller->sample_s(), 488.28125e-6);
  const double t0 = emu.Mg("TIME");
  emu.Samples(2048);  // one emulated second at TM 500
  EXPECT_EQ(emu.Mg("TIME") - t0, 2048);
}

TEST(EmuConformance, Case29EightHandlesThenIhtClosesTheOthers) {
  Emulator emu;  // handle A
  for (int h = 1; h < kNumHandles; ++h) {
    ASSERT_EQ(emu.controller->OpenHandle(HandleKind::kTcp, "127.0.0.1", 50000 + h, 23), h);
  }
  EXPECT_FALSE(emu.controller->OpenHandle(HandleKind::kTcp, "127.0.0.1", 50009, 23));
  const std::string th = emu("TH");
  EXPECT_EQ(th.find("AVAILABLE"), std::string::npos);
  EXPECT_NE(th.find("IHH TCP PORT 23 TO IP ADDRESS 127,0,0,1 PORT 50007"), std::string::npos);
  EXPECT_EQ(emu("IHT=>-3"), ":");
  EXPECT_EQ(emu.controller->TakeClosedHandles(), (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  const std::string after = emu("TH");
  EXPECT_NE(after.find("IHA TCP"), std::string::npos);
  EXPECT_NE(after.find("IHB AVAILABLE"), std::string::npos);
  EXPECT_EQ(emu("WH"), "IHA\r\n:");
}

TEST(EmuConformance, MgFormatsFourDecimalsWithASignSlot) {
  Emulator emu;
  EXPECT_EQ(emu("kx=-2.5"), ":");
  EXPECT_EQ(emu("MG kx"), "-2.5000\r\n:");
  EXPECT_EQ(emu("MG 1, kx, 3"), " 1.0000 -2.5000 3.0000\r\n:");
  EXPECT_EQ(emu("MG \"v=\", 7"), "v= 7.0000\r\n:");
  EXPECT_EQ(emu("MG nothere"), "?");
  const Result<std::vector<double>> numbers = ParseGalilNumbers(" 1.0000 -2.5000 3.0000");
  ASSERT_TRUE(numbers.ok());  // the link's lenient reading takes it
  EXPECT_EQ(numbers.value(), (std::vector<double>{1, -2.5, 3}));
}

TEST(EmuConformance, DownloadIsAcknowledgedAtItsStartAndEnd) {
  Emulator emu;
  EXPECT_EQ(emu("DL"), ":");
  EXPECT_EQ(emu("#KWATCH"), "");
  EXPECT_EQ(emu("JP #KWATCH"), "");
  EXPECT_EQ(emu("#OTHER;EN"), "");
  EXPECT_EQ(emu("\\"), ":");
  EXPECT_EQ(emu("XQ #OTHER,2"), ":");  // accepted, runs nothing
  EXPECT_EQ(emu("XQ #NOPE"), "?");
  EXPECT_TRUE(Matches(emu("TC1"), R"(^10 )"));
  EXPECT_EQ(emu("XQ #KWATCH,1"), ":");
  EXPECT_EQ(emu("MG _XQ1"), " 0.0000\r\n:");
  EXPECT_EQ(emu("DL"), "?");  // a program runs: HX first
  EXPECT_EQ(emu("HX"), ":");
  EXPECT_EQ(emu("MG _XQ1"), "-1.0000\r\n:");
}

}  // namespace
}  // namespace kurmet::galil::emu
