// #KWATCH, the controller-side watchdog (galil/emu/contour_watchdog.hpp): kwdog starved
// samples after the host's last segment, or the close of the TCP handle that issued CM, turn
// every motor off and flush the contour.
#include <gtest/gtest.h>

#include "tests/galil/emu_test_support.hpp"

namespace kurmet::galil::emu {
namespace {

/// A controller running #KWATCH on thread 1 with the motors on in contour mode.
struct Watched : testing::Emulator {
  Watched() {
    EXPECT_EQ((*this)("DL"), ":");
    (*this)("#KWATCH");
    (*this)("EN");
    EXPECT_EQ((*this)("\\"), ":");
    EXPECT_EQ((*this)("XQ #KWATCH,1"), ":");
    EXPECT_EQ((*this)("SH ABCD"), ":");
    EXPECT_EQ((*this)("CM ABCD"), ":");
  }
  double MotorsOff() { return Mg("_MOA") + Mg("_MOB") + Mg("_MOC") + Mg("_MOD"); }
};

TEST(EmuWatchdog, TripsAfterKwdogStarvedSamples) {
  Watched emu;
  ASSERT_EQ(emu("kwdog=4"), ":");
  for (int i = 0; i < 3; ++i) ASSERT_EQ(emu("CD 5,5,5,5=1"), ":");  // 6 samples
  emu.Samples(6 + 3);  // the segments, then 3 starved samples
  EXPECT_EQ(emu.MotorsOff(), 0);
  EXPECT_EQ(emu.Mg("kwdtrip"), 0);
  EXPECT_EQ(emu.Record().thread_status, 1 << 1);  // thread 1 runs
  emu.Samples(1);                                 // the 4th starved sample
  EXPECT_EQ(emu.MotorsOff(), 4);
  EXPECT_EQ(emu.Mg("kwdtrip"), 1);
  EXPECT_EQ(emu.Mg("kwdtime"), emu.Mg("TIME"));
  const DataRecord r = emu.Record();
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(r.axes[a].stop_code, kStopByOffOnError);
    EXPECT_EQ(r.axes[a].status & kStatusContour, 0);
  }
  EXPECT_EQ(r.contour_buffer_free, 511);
  EXPECT_EQ(emu("CD 1,1,1,1"), "?");  // the contour is over
}

TEST(EmuWatchdog, DefaultsToFourSamplesAndIgnoresPausesAndTerminators) {
  Watched emu;      // kwdog never set
  emu.Samples(50);  // CM given but no segment yet: nothing to starve
  ASSERT_EQ(emu("CD 2,2,2,2=1"), ":");
  emu.Samples(2 + 3);
  EXPECT_EQ(emu.MotorsOff(), 0);
  ASSERT_EQ(emu("DT -1"), ":");  // paused: the host holds the contour on purpose
  emu.Samples(20);
  EXPECT_EQ(emu.MotorsOff(), 0);
  ASSERT_EQ(emu("CD 0,0,0,0=0"), ":");
  ASSERT_EQ(emu("DT 1"), ":");
  emu.Samples(20);  // ended by its terminator: no trip
  EXPECT_EQ(emu.MotorsOff(), 0);
  EXPECT_EQ(emu.Record().axes[0].stop_code, kStopContourStopped);
}

TEST(EmuWatchdog, DefaultLimitTrips) {
  Watched emu;
  EXPECT_EQ(emu.Mg("kwdog"), 4);  // XQ #KWATCH defines it
  ASSERT_EQ(emu("CD 2,2,2,2=1"), ":");
  emu.Samples(2 + 4);
  EXPECT_EQ(emu.MotorsOff(), 4);
}

TEST(EmuWatchdog, TripsAtOnceWhenTheContourHandleCloses) {
  Watched emu;
  const int other = *emu.controller->OpenHandle(HandleKind::kTcp, "127.0.0.1", 50001, 23);
  ASSERT_EQ(emu("CD 100,100,100,100=8"), ":");
  emu.Samples(5);
  emu.controller->CloseHandle(other);  // not the one that issued CM
  EXPECT_EQ(emu.MotorsOff(), 0);
  emu.controller->CloseHandle(emu.handle);
  emu.handle = *emu.controller->OpenHandle(HandleKind::kTcp, "127.0.0.1", 50002, 23);
  EXPECT_EQ(emu.MotorsOff(), 4);
  EXPECT_EQ(emu.Mg("kwdtrip"), 1);
  EXPECT_EQ(emu.Mg("_CM"), 511);
}

TEST(EmuWatchdog, NothingTripsWithoutTheProgram) {
  testing::Emulator emu;
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("CD 2,2,2,2=1"), ":");
  emu.Samples(100);
  emu.controller->CloseHandle(emu.handle);
  emu.handle = *emu.controller->OpenHandle(HandleKind::kTcp, "127.0.0.1", 50002, 23);
  EXPECT_EQ(emu.Mg("_MOA"), 0);  // a DMC-4040 without a program holds the axes (galil.md §0)
  EXPECT_EQ(emu("MG kwdtrip"), "?");
}

TEST(EmuWatchdog, CountsOnlyWhileArmedOnceKwarmIsDefined) {
  Watched emu;
  ASSERT_EQ(emu("kwarm=0"), ":");
  ASSERT_EQ(emu("CD 2,2,2,2=1"), ":");
  emu.Samples(2 + 10);
  EXPECT_EQ(emu.MotorsOff(), 0);  // disarmed
  ASSERT_EQ(emu("kwarm=1"), ":");
  emu.Samples(3);
  EXPECT_EQ(emu.MotorsOff(), 0);
  emu.Samples(1);  // the 4th armed starved sample
  EXPECT_EQ(emu.MotorsOff(), 4);
  EXPECT_EQ(emu.Mg("kwarm"), 0);
  EXPECT_EQ(emu("CD 0,0,0,0=0"), ":");  // the contour is already over: nothing to end
}

TEST(EmuWatchdog, HaltedProgramDoesNotTrip) {
  Watched emu;
  ASSERT_EQ(emu("HX1"), ":");
  ASSERT_EQ(emu("CD 2,2,2,2=1"), ":");
  emu.Samples(50);
  EXPECT_EQ(emu.MotorsOff(), 0);
}

}  // namespace
}  // namespace kurmet::galil::emu
