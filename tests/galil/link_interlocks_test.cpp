// The host's interlocks (galil/link_interlocks.hpp) on hand-made records, against the
// limits worked out by hand from Tables A.4, A.6, A.8 and A.9 (configs/plant/kurmet.yaml)
// and configs/galil.yaml's wiring.
#include "galil/link_interlocks.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::galil {
namespace {

struct Rig {
  GalilConfig config = LoadGalilConfig(DefaultGalilConfigPath());
  plant::PlantParameters host = plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
  InterlockLimits limits = MakeInterlockLimits(host, config);
};

/// A record with every potentiometer at the angle (1 V/rad, 0 V offset: raw = volts x
/// 3276.8 at AQ 2) and the motors still.
DataRecord RecordWithJoints(const GalilConfig& config, double angle_rad) {
  DataRecord record;
  for (const PotentiometerConfig& p : config.potentiometers) {
    record.axes[p.analog_input - 1].analog_raw =
        static_cast<std::int16_t>(std::lround(angle_rad * p.v_per_rad * 3276.8));
  }
  return record;
}

TEST(LinkInterlocks, LimitsComeFromTheThesisTables) {
  const Rig rig;
  // Table A.6's stops widened by link.joint_limit_margin_rad (0.1 rad).
  EXPECT_NEAR(rig.limits.joint_max_rad[0], 1.232 + 0.1, 1e-12);
  EXPECT_NEAR(rig.limits.joint_min_rad[1], 0.0 - 0.1, 1e-12);
  EXPECT_NEAR(rig.limits.joint_max_rad[3], 2.175 + 0.1, 1e-12);
  // link.motor_overspeed_factor (1.2) x 48 V / 0.0276 V s/rad (Tables A.9, A.4).
  EXPECT_NEAR(rig.limits.max_motor_speed_rad_s, 1.2 * 1739.13, 0.01);
  // 20 A at 10 V: 2 A/V (Table A.8; galil.yaml's servo gains assume it).
  EXPECT_DOUBLE_EQ(rig.limits.max_current_a, 20.0);
  EXPECT_DOUBLE_EQ(rig.limits.amplifier_a_per_v, 2.0);
}

TEST(LinkInterlocks, ARecordInsideEveryLimitPasses) {
  const Rig rig;
  DataRecord record = RecordWithJoints(rig.config, 0.5);
  // 800 rad/s and 18 A on every motor: a hard thrust, still inside.
  for (AxisRecord& axis : record.axes) {
    axis.velocity_raw = static_cast<std::int32_t>(800.0 / (2 * M_PI / 2000.0) * 64.0);
    axis.torque_raw = static_cast<std::int32_t>(9.0 / 9.998 * 32767.0);
  }
  EXPECT_EQ(CheckInterlocks(record, rig.config, rig.limits), "");
}

TEST(LinkInterlocks, EachBrokenLimitIsNamed) {
  const Rig rig;
  const DataRecord beyond_stop = RecordWithJoints(rig.config, 1.40);  // hips past 1.332
  const std::string joint = CheckInterlocks(beyond_stop, rig.config, rig.limits);
  EXPECT_NE(joint.find("right hip potentiometer reads 1.4"), std::string::npos) << joint;

  DataRecord fast = RecordWithJoints(rig.config, 0.5);
  fast.axes[rig.config.motor_axis[3]].velocity_raw =
      static_cast<std::int32_t>(2100.0 / (2 * M_PI / 2000.0) * 64.0);
  const std::string speed = CheckInterlocks(fast, rig.config, rig.limits);
  EXPECT_NE(speed.find("motor left_shank turns at 2100"), std::string::npos) << speed;

  // TK (9.99 V) keeps a 2 A/V amplifier's command within its 20 A peak; with a 12 A limit
  // (a continuous-only amplifier) the same command is beyond it.
  DataRecord overdriven = RecordWithJoints(rig.config, 0.5);
  overdriven.axes[rig.config.motor_axis[1]].torque_raw = 32767;  // 9.998 V: 19.996 A
  EXPECT_EQ(CheckInterlocks(overdriven, rig.config, rig.limits), "");
  InterlockLimits strict = rig.limits;
  strict.max_current_a = 12.0;
  const std::string current = CheckInterlocks(overdriven, rig.config, strict);
  EXPECT_NE(current.find("motor right_shank is commanded 19.99"), std::string::npos) << current;
}

}  // namespace
}  // namespace kurmet::galil
