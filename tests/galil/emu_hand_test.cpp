// The virtual hand (khand, kthigh, kshank) and the Galil's own sensors of the held and the
// released robot (galil.md §6 cases 15-17): the torso height read back through the boom
// encoder (App. C: h = pivot height + (L + l/2) sin(theta_B2 - pi/2)), the potentiometers
// through the 12-bit ±10 V inputs, the foot switches on @IN[1] and @IN[2].
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/held_pose.hpp"
#include "tests/galil/emu_test_support.hpp"

namespace kurmet::galil::emu {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kBoomCountsPerRev = 10000;  // configs/galil.yaml auxiliary encoders
constexpr double kPivotHeight_m = 0.5;       // configs/plant/kurmet.yaml boom.pivot_height_m

/// The torso height from the boom pitch encoder (axis B's aux input, zero at pi/2).
double TorsoHeightFromRecord(const DataRecord& r, double radius_m) {
  const double theta_b2 = r.axes[1].aux_counts * 2 * kPi / kBoomCountsPerRev + kPi / 2;
  return kPivotHeight_m + radius_m * std::sin(theta_b2 - kPi / 2);
}

TEST(EmuHand, HeldAtTheHeightAndStill) {
  testing::Emulator emu;
  const double radius_m = emu.controller->plant().model().torso_centre_radius_m;
  ASSERT_EQ(emu("kthigh=0.3"), ":");
  ASSERT_EQ(emu("kshank=0.6"), ":");
  emu.Samples(10);
  const double t0 = emu.Mg("TIME");
  ASSERT_EQ(emu("SH"), ":");
  ASSERT_EQ(emu("khand=0.7"), ":");
  EXPECT_EQ(emu.Mg("TIME"), t0);  // TIME goes on
  EXPECT_EQ(emu.Mg("_MOA") + emu.Mg("_MOB") + emu.Mg("_MOC") + emu.Mg("_MOD"), 4);
  const DataRecord held = emu.Record();
  EXPECT_NEAR(TorsoHeightFromRecord(held, radius_m), 0.7, radius_m * 2 * kPi / kBoomCountsPerRev);
  // case 15 (appended: GCC 12 misreads "text" + std::string as an overlapping copy)
  EXPECT_EQ(emu("TDB"),
            std::string(" ").append(std::to_string(held.axes[1].aux_counts)).append("\r\n:"));
  for (int a = 0; a < 4; ++a) EXPECT_EQ(held.axes[a].position_error_counts, 0);
  emu.Samples(200);
  const DataRecord later = emu.Record();
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(later.axes[a].motor_counts, held.axes[a].motor_counts);
    EXPECT_EQ(later.axes[a].aux_counts, held.axes[a].aux_counts);
  }
  // Case 16: the hips read theta_t = 0.3 rad at 1 V/rad: 0.3 V is 61.44 steps of 20/4096 V,
  // so 61 steps (0.2978515625 V) and a record field of 61 x 16; the knees theta_s - theta_t.
  EXPECT_EQ(emu("MG @AN[1]"), " 0.2979\r\n:");
  EXPECT_EQ(later.axes[0].analog_raw, 61 * 16);
  EXPECT_EQ(later.axes[2].analog_raw, 61 * 16);                // left hip on @AN[3]
  EXPECT_EQ(later.axes[1].analog_raw, 61 * 16);                // knee: 0.6 - 0.3 rad
  EXPECT_EQ(emu("MG @IN[1], @IN[2]"), " 0.0000 0.0000\r\n:");  // in the air
}

TEST(EmuHand, RejectsPosesOutsideTheHeldRange) {
  testing::Emulator emu;
  EXPECT_EQ(emu("khand=5"), "?");  // above 90 % of the boom's reach
  EXPECT_EQ(emu("TC"), "6\r\n:");
  EXPECT_EQ(emu("khand=-0.1"), "?");
  EXPECT_EQ(emu("khand=0.45"), "?");  // the straight legs would be in the ground
  EXPECT_EQ(emu("kthigh=2"), ":");    // checked when the hand takes the robot
  EXPECT_EQ(emu("khand=0.7"), "?");
  EXPECT_EQ(emu.Mg("khand"), 0.6);  // unchanged
}

TEST(EmuHand, LetGoTheRobotFallsAndLands) {
  testing::Emulator emu;
  const plant::PlantModel& model = emu.controller->plant().model();
  const double radius_m = model.torso_centre_radius_m;
  ASSERT_EQ(emu("kthigh=-0.3"), ":");
  ASSERT_EQ(emu("kshank=0.3"), ":");
  // Feet 3 cm above the ground.
  const plant::StartPose probe{0.6, -0.3, 0.3};
  const double height = 0.6 - plant::LowestFootPointHeight(model, probe) + 0.03;
  ASSERT_EQ(emu("khand=" + std::to_string(height)), ":");
  ASSERT_EQ(emu("SH"), ":");  // the motors hold the legs with a contour of zero increments
  ASSERT_EQ(emu("CM ABCD"), ":");
  for (int i = 0; i < 400; ++i) ASSERT_EQ(emu("CD 0,0,0,0"), ":");
  const double held_height = TorsoHeightFromRecord(emu.Record(), radius_m);
  emu.Samples(100);
  EXPECT_NEAR(TorsoHeightFromRecord(emu.Record(), radius_m), held_height, 1e-3);  // still held
  ASSERT_EQ(emu("khand=0"), ":");
  emu.Samples(150);  // 0.15 s
  const double fallen = TorsoHeightFromRecord(emu.Record(), radius_m);
  EXPECT_LT(fallen, held_height - 0.02);
  emu.Samples(350);  // landed (a free fall of 3 cm takes 78 ms)
  EXPECT_EQ(emu("MG @IN[1], @IN[2]"), " 1.0000 1.0000\r\n:");  // case 17
  EXPECT_EQ(emu.Record().input_banks[0] & 0x3, 0x3);
  EXPECT_TRUE(emu.controller->plant().fault().empty()) << emu.controller->plant().fault();
}

}  // namespace
}  // namespace kurmet::galil::emu
