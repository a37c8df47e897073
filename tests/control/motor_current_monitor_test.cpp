// The host's view of the motor currents against hand calculations from the nominal plant's
// Tables A.8-A.9 values: Kp 12 A/rad, Kd 0.08 A s/rad (motor side), the amplifier's 20 A peak
// for 2 s then 12 A continuous, a leg's supply sure of 3 x 624 W / 48 V = 39 A.
#include "control/hopping/motor_current_monitor.hpp"

#include <gtest/gtest.h>

#include "tests/control/nominal_model.hpp"

namespace kurmet::control {
namespace {

constexpr double kPeriod_s = 0.001;

plant::MotorCommand Setpoints(double value_rad) {
  plant::MotorCommand c;
  c.motor_setpoint_rad.fill(value_rad);
  return c;
}

TEST(MotorCurrentMonitor, ThePdCommandFromTheSetpointAndTheEncoder) {
  const auto model = testing::NominalModel();
  ASSERT_EQ(model->parameters.position_loop.proportional_gain_a_rad, 12.0);
  ASSERT_EQ(model->parameters.position_loop.derivative_gain_a_s_rad, 0.08);
  MotorCurrentMonitor m(*model);
  m.Start(Setpoints(0.0));
  // 1 rad behind the setpoint, standing still: 12 A, below the peak.
  MotorCurrents c = m.Update({-1.0, 0, 0, 0}, Setpoints(0.0), kPeriod_s);
  EXPECT_DOUBLE_EQ(c.peak_command_a, 12.0);
  EXPECT_FALSE(c.saturated);
  // Now moving 0.1 rad in the tick toward it (100 rad/s): 12 x 0.9 - 0.08 x 100 = 2.8 A.
  c = m.Update({-0.9, 0, 0, 0}, Setpoints(0.0), kPeriod_s);
  EXPECT_NEAR(c.peak_command_a, 2.8, 1e-9);
  // 2 rad behind: 24 A asked, the amplifier's 20 A peak reached.
  m.Start(Setpoints(0.0));
  c = m.Update({-2.0, 0, 0, 0}, Setpoints(0.0), kPeriod_s);
  EXPECT_DOUBLE_EQ(c.peak_command_a, 24.0);
  EXPECT_TRUE(c.saturated);
}

TEST(MotorCurrentMonitor, TheAmplifierFoldsBackAfterTwoSecondsAtItsPeak) {
  const auto model = testing::NominalModel();
  MotorCurrentMonitor m(*model);
  m.Start(Setpoints(0.0));
  // At 20 A the I^2 t heat grows by (20^2 - 12^2) A^2 per second and the allowance is
  // (20^2 - 12^2) x 2 s: 2000 ticks at the peak, the 2001st limited to 12 A.
  for (int tick = 1; tick <= 2000; ++tick) {
    ASSERT_FALSE(m.Update({-2.0, 0, 0, 0}, Setpoints(0.0), kPeriod_s).folded_back) << tick;
  }
  EXPECT_TRUE(m.Update({-2.0, 0, 0, 0}, Setpoints(0.0), kPeriod_s).folded_back);
  // Start: cold again.
  m.Start(Setpoints(0.0));
  EXPECT_FALSE(m.Update({-2.0, 0, 0, 0}, Setpoints(0.0), kPeriod_s).folded_back);
}

TEST(MotorCurrentMonitor, ALegsTwoCurrentsAgainstItsSupply) {
  const auto model = testing::NominalModel();
  EXPECT_NEAR(model->motor.leg_supply_current_bound_a, 3 * 624.0 / 48.0, 1e-12);
  MotorCurrentMonitor m(*model);
  m.Start(Setpoints(0.0));
  // The left thigh and shank (motors 2, 3) at 20 A each: 40 A > 39 A.
  EXPECT_TRUE(m.Update({0, 0, -2.0, -2.0}, Setpoints(0.0), kPeriod_s).supply_limited);
  // 20 + 18 A = 38 A: within; and 20 A in each leg's thigh only, also within.
  m.Start(Setpoints(0.0));
  EXPECT_FALSE(m.Update({0, 0, -2.0, -1.5}, Setpoints(0.0), kPeriod_s).supply_limited);
  m.Start(Setpoints(0.0));
  EXPECT_FALSE(m.Update({-2.0, 0, -2.0, 0}, Setpoints(0.0), kPeriod_s).supply_limited);
}

}  // namespace
}  // namespace kurmet::control
