// Joint limits (Table A.6) as one-sided Hunt-Crossley stops.
#include "plant/joint_limits.hpp"

#include <gtest/gtest.h>

#include <random>

#include "plant/plant_config.hpp"

namespace kurmet::plant {
namespace {

constexpr double kTorqueTol_nm = 1e-12;  // products of O(1e3) and O(1e-3): round-off

TEST(JointLimits, FreeInsideTheRange) {
  const auto lim = LoadPlantParameters(DefaultPlantConfigPath()).joint_limits;
  for (double a : {lim.knee_min_rad, 0.5, 1.0, lim.knee_max_rad}) {
    const auto t = CalcJointLimitTorque(a, 3.0, lim.knee_min_rad, lim.knee_max_rad,
                                        lim.stiffness_nm_rad, lim.damping_nm_s_rad2);
    EXPECT_EQ(t.torque_nm, 0.0);
    EXPECT_EQ(t.potential_energy_j, 0.0);
  }
}

TEST(JointLimits, StiffSpringWithPenetrationDampingThatNeverPulls) {
  const auto lim = LoadPlantParameters(DefaultPlantConfigPath()).joint_limits;
  const double K = lim.stiffness_nm_rad, lambda = lim.damping_nm_s_rad2;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pen(0.0, 0.05), rate(-50.0, 50.0);
  for (int i = 0; i < 2000; ++i) {
    const double p = pen(rng), w = rate(rng);
    // Below the minimum: pushes positive.
    const auto lo = CalcJointLimitTorque(lim.knee_min_rad - p, w, lim.knee_min_rad,
                                         lim.knee_max_rad, K, lambda);
    const double push_lo = K * p - lambda * p * w;
    EXPECT_NEAR(lo.torque_nm, push_lo > 0 ? push_lo : 0.0, kTorqueTol_nm);
    EXPECT_GE(lo.torque_nm, 0.0);
    EXPECT_NEAR(lo.potential_energy_j, 0.5 * K * p * p, kTorqueTol_nm);
    // Above the maximum: pushes negative.
    const auto hi = CalcJointLimitTorque(lim.knee_max_rad + p, w, lim.knee_min_rad,
                                         lim.knee_max_rad, K, lambda);
    const double push_hi = K * p + lambda * p * w;
    EXPECT_NEAR(hi.torque_nm, push_hi > 0 ? -push_hi : 0.0, kTorqueTol_nm);
    EXPECT_LE(hi.torque_nm, 0.0);
  }
}

}  // namespace
}  // namespace kurmet::plant
