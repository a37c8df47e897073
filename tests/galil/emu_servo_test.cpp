// The servo of one axis against hand calculations: the PD filter on counts
// (volts = (KP e + KD (e - e_prev)) 9.998 / 32767, galil.md §2.3), the amplifier at 2 A/V
// (20 A peak at 10 V, configs/plant/kurmet.yaml), TL, TK and the amplifier's fold-back.
// The robot is held by the hand (power-up), so the encoders stay put and the error is the
// contour's reference alone.
#include <gtest/gtest.h>

#include "tests/galil/emu_test_support.hpp"

namespace kurmet::galil::emu {
namespace {

constexpr double kVoltsPerUnit = 9.998 / 32767.0;  // galil.md §2.3
constexpr double kAmpsPerVolt = 20.0 / 10.0;       // AZBDC20A8 peak at a 10 V command

TEST(EmuServo, OnePdSampleByHand) {
  testing::Emulator emu;
  ASSERT_EQ(emu("KP 61.75,61.75,61.75,61.75"), ":");  // configs/galil.yaml's gains
  ASSERT_EQ(emu("KD 843.5,843.5,843.5,843.5"), ":");
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("CD 20,0,-20,0=1"), ":");  // 10 counts per sample for 2 samples
  emu.Samples(1);
  // e = 10, e_prev = 0 (SH starts from a zero error): (61.75 * 10 + 843.5 * 10) units.
  const double v1 = (61.75 * 10 + 843.5 * (10 - 0)) * kVoltsPerUnit;
  EXPECT_NEAR(emu.controller->last_current_a()[0], v1 * kAmpsPerVolt, 1e-12);
  EXPECT_NEAR(emu.controller->last_current_a()[2], -v1 * kAmpsPerVolt, 1e-12);
  EXPECT_EQ(emu.controller->last_current_a()[1], 0.0);
  EXPECT_EQ(emu.Record().axes[0].torque_raw, 9053);  // 9052.5 units, rounded
  emu.Samples(1);
  // e = 20, e_prev = 10.
  const double v2 = (61.75 * 20 + 843.5 * (20 - 10)) * kVoltsPerUnit;
  EXPECT_NEAR(emu.controller->last_current_a()[0], v2 * kAmpsPerVolt, 1e-12);
  EXPECT_EQ(emu("TTA"), " 2.9505\r\n:");  // 9670 units = 2.95055 V
  EXPECT_EQ(emu("TEA"), " 20\r\n:");
}

TEST(EmuServo, TorqueLimitClampsTheOutput) {
  testing::Emulator emu;
  ASSERT_EQ(emu("KP 1000,1000,1000,1000"), ":");
  ASSERT_EQ(emu("TL 1.5,1.5,1.5,1.5"), ":");
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("CD 5000,-5000,0,0=1"), ":");
  emu.Samples(2);
  EXPECT_DOUBLE_EQ(emu.controller->last_current_a()[0], 1.5 * kAmpsPerVolt);
  EXPECT_DOUBLE_EQ(emu.controller->last_current_a()[1], -1.5 * kAmpsPerVolt);
}

TEST(EmuServo, PeakTorqueForOneSecondThenTheContinuousLimit) {
  testing::Emulator emu;  // TM 1000: 1024 samples per second
  ASSERT_EQ(emu("KP 1000,1000,1000,1000"), ":");
  ASSERT_EQ(emu("TL 1,1,1,1"), ":");
  ASSERT_EQ(emu("TK 3,3,3,3"), ":");
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("CD 30000,0,0,0=1"), ":");
  // At 3 V the allowance (3^2 - 1^2) V^2 x 1 s lasts 1 s: 1024 samples of 8 V^2 / 1024 s.
  emu.Samples(1000);
  EXPECT_DOUBLE_EQ(emu.controller->last_current_a()[0], 3.0 * kAmpsPerVolt);
  emu.Samples(100);
  EXPECT_DOUBLE_EQ(emu.controller->last_current_a()[0], 1.0 * kAmpsPerVolt);
}

TEST(EmuServo, AmplifierFoldsBackAfterTwoSecondsAtPeak) {
  testing::Emulator emu;
  ASSERT_EQ(emu("KP 1000,1000,1000,1000"), ":");  // TL 9.998 (default): 19.996 A
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM ABCD"), ":");
  ASSERT_EQ(emu("CD 30000,0,0,0=1"), ":");
  emu.Samples(100);
  EXPECT_NEAR(emu.controller->last_current_a()[0], 9.998 * kAmpsPerVolt, 1e-12);
  // Heat (19.996^2 - 12^2) A^2 per second reaches (20^2 - 12^2) x 2 s after 2.0013 s.
  emu.Samples(2100 - 100);
  EXPECT_DOUBLE_EQ(emu.controller->last_current_a()[0], 12.0);
}

TEST(EmuServo, OffOnErrorTurnsTheMotorOff) {
  testing::Emulator emu;
  ASSERT_EQ(emu("ER 150,150,150,150"), ":");
  ASSERT_EQ(emu("OE 1,0,0,0"), ":");
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("CM AB"), ":");
  ASSERT_EQ(emu("CD 202,202=1"), ":");  // 101 counts per sample
  emu.Samples(1);                       // e = 101 <= ER
  EXPECT_EQ(emu.Mg("_MOA"), 0);
  emu.Samples(1);  // e = 202 > ER
  EXPECT_EQ(emu.Mg("_MOA"), 1);
  EXPECT_EQ(emu.Mg("_SCA"), kStopByOffOnError);
  EXPECT_EQ(emu.Mg("_MOB"), 0);  // OE 0 on B
  EXPECT_EQ(emu.controller->last_current_a()[0], 0.0);
}

}  // namespace
}  // namespace kurmet::galil::emu
