// Contour interpolation (galil.md §2.5): one point per sample, each sample's move the
// difference of round(increment * k / n), so a segment adds exactly its increment; checked
// against points computed by hand and against the sum of many segments.
#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "galil/emu/contour_buffer.hpp"
#include "tests/galil/emu_test_support.hpp"

namespace kurmet::galil::emu {
namespace {

using testing::Emulator;

TEST(EmuContour, SevenCountsOverEightSamplesByHand) {
  ContourBuffer buffer;
  ASSERT_TRUE(buffer.Push({{7, -7, 0, 1}, 3, false}));  // DT 3: 8 samples
  // round(7 k / 8), k = 1..8: 1, 2, 3, 4 (3.5 rounds away from zero), 4, 5, 6, 7.
  const int a[8] = {1, 1, 1, 1, 0, 1, 1, 1};
  // round(1 k / 8): 0, 0, 0, 1 (0.5), 1, 1, 1, 1.
  const int d[8] = {0, 0, 0, 1, 0, 0, 0, 0};
  for (int k = 0; k < 8; ++k) {
    const ContourBuffer::Step step = buffer.Advance(1);
    EXPECT_EQ(step.increment_counts[0], a[k]) << k;
    EXPECT_EQ(step.increment_counts[1], -a[k]) << k;  // symmetric about zero
    EXPECT_EQ(step.increment_counts[2], 0);
    EXPECT_EQ(step.increment_counts[3], d[k]) << k;
  }
  EXPECT_FALSE(buffer.busy());
  EXPECT_EQ(buffer.Advance(1).increment_counts[0], 0);  // starved: no move
  EXPECT_EQ(buffer.segments_completed(), 1u);
}

TEST(EmuContour, SegmentsFreeTheirSlotWhenTheyStartAndTheTerminatorEnds) {
  ContourBuffer buffer;
  EXPECT_EQ(buffer.free_slots(), 511);
  buffer.Push({{2, 0, 0, 0}, 0, false});
  buffer.Push({{0, 0, 0, 0}, 0, true});
  EXPECT_EQ(buffer.free_slots(), 509);
  EXPECT_FALSE(buffer.Advance(1).terminated);  // DT 1: the segment's first of 2 samples
  EXPECT_EQ(buffer.free_slots(), 510);
  EXPECT_TRUE(buffer.Advance(1).terminated);  // its last sample, then the terminator
  EXPECT_FALSE(buffer.busy());
}

TEST(EmuContour, ManyRandomSegmentsAddUpExactly) {
  Emulator emu;
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("DT -1"), ":");
  std::mt19937 random(7);
  std::uniform_int_distribution<int> increment(-32767, 32767), dt(1, 4);
  std::array<long, 4> sum{};
  int samples = 0;
  for (int i = 0; i < 200; ++i) {
    std::array<int, 4> v{};
    std::string line = "CD ";
    for (int a = 0; a < 4; ++a) {
      v[a] = increment(random);
      sum[a] += v[a];
      line += std::to_string(v[a]) + (a < 3 ? "," : "");
    }
    const int n = dt(random);
    samples += 1 << n;
    ASSERT_EQ(emu(line + "=" + std::to_string(n)), ":") << line;
  }
  const DataRecord before = emu.Record();
  ASSERT_EQ(emu("DT 1"), ":");
  emu.Samples(samples - 1);
  const DataRecord almost = emu.Record();
  emu.Samples(1);
  const DataRecord after = emu.Record();
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(after.axes[a].reference_counts - before.axes[a].reference_counts, sum[a]);
  }
  EXPECT_NE(almost.axes[0].reference_counts, after.axes[0].reference_counts);
  EXPECT_EQ(emu.Mg("_CM"), 511);
}

TEST(EmuContour, SegmentTimeComesFromCdOrTheDtInForce) {
  Emulator emu;
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM A"), ":");
  ASSERT_EQ(emu("DT 2"), ":");
  ASSERT_EQ(emu("CD 8"), ":");    // the DT in force when sent, 2: 4 samples
  ASSERT_EQ(emu("CD 8=3"), ":");  // 8 samples, and DT 3 for the segments sent after it
  ASSERT_EQ(emu("CD 8"), ":");    // 8 samples
  const std::int32_t start = emu.Record().axes[0].reference_counts;
  emu.Samples(4);
  EXPECT_EQ(emu.Record().axes[0].reference_counts - start, 8);
  emu.Samples(8);
  EXPECT_EQ(emu.Record().axes[0].reference_counts - start, 16);
  emu.Samples(4);
  EXPECT_EQ(emu.Record().axes[0].reference_counts - start, 20);  // halfway through the third
  EXPECT_EQ(emu.Record().axes[1].status & kStatusContour, 0);    // B is not a contour axis
  EXPECT_EQ(emu("DT ?"), " 3\r\n:");
}

TEST(EmuContour, StopAndAbortFlushTheContour) {
  Emulator emu;
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("CM ABCD"), "?");  // a contour is in progress
  ASSERT_EQ(emu("CD 100,100,100,100=8"), ":");
  emu.Samples(3);
  ASSERT_EQ(emu("ST"), ":");
  EXPECT_EQ(emu.Mg("_CM"), 511);
  EXPECT_EQ(emu.Record().axes[2].stop_code, kStopByST);
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("AB 1"), ":");
  EXPECT_EQ(emu.Record().axes[0].stop_code, kStopByAB);
  EXPECT_EQ(emu.Mg("_MOA"), 0);  // OE 0: AB leaves the motors on
}

}  // namespace
}  // namespace kurmet::galil::emu
