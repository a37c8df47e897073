// USEA element (Sec. 2.3.3, Eq. 2.5-2.10 with NOTES.md's fix of Eq. 2.10).
#include "plant/usea.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::plant {
namespace {

// Torques are sums of a few products of O(1..100) numbers: a few ulps of 100 N m.
constexpr double kTorqueTol_nm = 1e-11;
// Extensions are O(0.1 rad); inverting the static curve is two flops: a few ulps.
constexpr double kAngleTol_rad = 1e-13;

class UseaTest : public ::testing::Test {
 protected:
  UseaParameters u = LoadPlantParameters(DefaultPlantConfigPath()).usea;
  double n = LoadPlantParameters(DefaultPlantConfigPath()).gearbox.ratio;
  double theta_p() const { return u.pretension_torque_nm / u.spring_stiffness_nm_rad; }

  /// Evaluates with the spring extension `ext` (loading direction) and its rate, the link
  /// at angle `link` with rate `link_rate`.
  UseaTorques At(double direction, double ext, double ext_rate, double link = 0.3,
                 double link_rate = 0.7) const {
    const double motor = n * (link + direction * ext);
    const double motor_rate = n * (link_rate + direction * ext_rate);
    return CalcUseaTorques(u, n, direction, link, link_rate, motor, motor_rate);
  }
};

TEST_F(UseaTest, PretensionDeflectionIsTauOverKs) {
  // NOTES.md: theta_p = 2 / 30 = 0.0667 rad; the model carries it as a constant.
  const PlantModel model = LoadPlantModel(DefaultPlantConfigPath());
  EXPECT_NEAR(model.usea.pretension_deflection_rad, 2.0 / 30.0, kAngleTol_rad);
  EXPECT_NEAR(theta_p(), 2.0 / 30.0, kAngleTol_rad);
}

TEST_F(UseaTest, SpringRegionIsKsTimesExtension) {
  for (double d : {+1.0, -1.0}) {
    for (double ext : {theta_p() + 1e-9, 0.1, 0.5, 1.3}) {
      const UseaTorques t = At(d, ext, 0.4);
      EXPECT_NEAR(t.link_torque_nm, d * u.spring_stiffness_nm_rad * ext, kTorqueTol_nm);
      EXPECT_EQ(t.hardstop_torque_nm, 0.0);
      EXPECT_LT(t.hardstop_gap_rad, 0.0);
      EXPECT_NEAR(t.potential_energy_j, 0.5 * u.spring_stiffness_nm_rad * ext * ext, kTorqueTol_nm);
    }
  }
}

TEST_F(UseaTest, MatchesThesisEquations29And210WhileTheHardstopPushes) {
  // Eq. 2.9 (thigh) and Eq. 2.10 (shank, spring term Ks(theta_m/n - theta_s), NOTES.md),
  // evaluated literally on random states where the hardstop is engaged and pushing.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.0, 1.0), rate(-3.0, 3.0), pen(0.0, 0.05);
  const double Ks = u.spring_stiffness_nm_rad, Kc = u.hardstop_stiffness_nm_rad,
               lc = u.hardstop_damping_nm_s_rad2, tp = theta_p();
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const double link = angle(rng), link_rate = rate(rng);
    const double p = pen(rng), motor_rate = n * rate(rng);
    // Thigh: engaged when theta_m/n - theta_p <= theta_t.
    {
      const double motor = n * (link + tp - p);
      const double phi = motor / n - link, phi_rate = motor_rate / n - link_rate;
      const double thesis = Ks * phi + Kc * (phi - tp) + lc * std::abs(phi - tp) * phi_rate;
      const double push = Kc * p - lc * p * phi_rate;  // what the elastomer does on the link
      if (push > 0.0) {
        const auto t = CalcUseaTorques(u, n, +1.0, link, link_rate, motor, motor_rate);
        EXPECT_NEAR(t.link_torque_nm, thesis, kTorqueTol_nm);
        ++checked;
      }
    }
    // Shank: engaged when theta_m/n + theta_p >= theta_s.
    {
      const double motor = n * (link - tp + p);
      const double phi = motor / n - link, phi_rate = motor_rate / n - link_rate;
      const double thesis = Ks * phi + Kc * (phi + tp) + lc * std::abs(phi + tp) * phi_rate;
      const double push = Kc * p + lc * p * phi_rate;
      if (push > 0.0) {
        const auto t = CalcUseaTorques(u, n, -1.0, link, link_rate, motor, motor_rate);
        EXPECT_NEAR(t.link_torque_nm, thesis, kTorqueTol_nm);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(UseaTest, HardstopEngagesAtThePretensionDeflection) {
  for (double d : {+1.0, -1.0}) {
    const double tp = theta_p();
    const UseaTorques above = At(d, tp + 1e-9, 0.0);
    const UseaTorques at = At(d, tp, 0.0);
    const UseaTorques below = At(d, tp - 1e-3, 0.0);
    EXPECT_EQ(above.hardstop_torque_nm, 0.0);
    EXPECT_NEAR(at.hardstop_gap_rad, 0.0, kAngleTol_rad);
    EXPECT_NEAR(at.hardstop_torque_nm, 0.0, kTorqueTol_nm);
    // 1 mrad into the stop: the elastomer pushes the link against the loading direction.
    EXPECT_NEAR(below.hardstop_torque_nm, -d * u.hardstop_stiffness_nm_rad * 1e-3, 1e-9);
    EXPECT_NEAR(below.hardstop_gap_rad, 1e-3, 1e-12);
    // The torque is continuous at engagement: K_s theta_p on both sides.
    EXPECT_NEAR(above.link_torque_nm, d * u.pretension_torque_nm, 1e-7);
    EXPECT_NEAR(at.link_torque_nm, d * u.pretension_torque_nm, 1e-7);
  }
}

TEST_F(UseaTest, UnloadedRestExtensionCarriesNoTorque) {
  const double e = UnloadedUseaExtension(u);
  // K_s e = K_c (theta_p - e): e = K_c theta_p / (K_s + K_c) = 300 * 0.0667 / 330.
  EXPECT_NEAR(e,
              u.hardstop_stiffness_nm_rad * theta_p() /
                  (u.spring_stiffness_nm_rad + u.hardstop_stiffness_nm_rad),
              kAngleTol_rad);
  for (double d : {+1.0, -1.0}) {
    const UseaTorques t = At(d, e, 0.0);
    EXPECT_NEAR(t.link_torque_nm, 0.0, kTorqueTol_nm);
    EXPECT_NEAR(t.spring_torque_nm, d * u.spring_stiffness_nm_rad * e, kTorqueTol_nm);
    EXPECT_GT(t.hardstop_gap_rad, 0.0);
  }
}

TEST_F(UseaTest, HardstopNeverPulls) {
  for (double d : {+1.0, -1.0}) {
    for (double pen : {1e-4, 1e-3, 0.01}) {
      // Separating fast: lambda_c pen ext_rate exceeds K_c pen when ext_rate > K_c / lambda_c.
      for (double ext_rate : {6.0, 20.0, 100.0}) {
        const UseaTorques t = At(d, theta_p() - pen, ext_rate);
        EXPECT_TRUE(d * t.hardstop_torque_nm <= 0.0) << "hardstop pulls: " << t.hardstop_torque_nm;
        if (ext_rate > u.hardstop_stiffness_nm_rad / u.hardstop_damping_nm_s_rad2) {
          EXPECT_EQ(t.hardstop_torque_nm, 0.0);
          EXPECT_NEAR(t.link_torque_nm, t.spring_torque_nm, 0.0);
        }
      }
    }
  }
}

TEST_F(UseaTest, ShankIsTheMirrorOfTheThigh) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(-1.0, 1.0), r(-5.0, 5.0);
  for (int i = 0; i < 500; ++i) {
    const double link = a(rng), link_rate = r(rng), motor = n * a(rng), motor_rate = n * r(rng);
    const auto thigh = CalcUseaTorques(u, n, +1.0, link, link_rate, motor, motor_rate);
    const auto shank = CalcUseaTorques(u, n, -1.0, -link, -link_rate, -motor, -motor_rate);
    EXPECT_NEAR(shank.link_torque_nm, -thigh.link_torque_nm, kTorqueTol_nm);
    EXPECT_NEAR(shank.hardstop_gap_rad, thigh.hardstop_gap_rad, kAngleTol_rad);
    EXPECT_NEAR(shank.potential_energy_j, thigh.potential_energy_j, kTorqueTol_nm);
  }
  // Thesis sign convention: a thigh motor ahead of its link pulls the link positive (Eq. 2.5);
  // a shank motor behind its link pulls it negative (Eq. 2.6).
  EXPECT_GT(CalcUseaTorques(u, n, +1.0, 0.0, 0.0, n * 0.5, 0.0).link_torque_nm, 0.0);
  EXPECT_LT(CalcUseaTorques(u, n, -1.0, 0.0, 0.0, -n * 0.5, 0.0).link_torque_nm, 0.0);
}

TEST_F(UseaTest, PotentialEnergyIsTheIntegralOfTheStaticTorque) {
  // -dV/d(theta_link) = static link torque (rates zero), checked by central differences.
  const double h = 1e-6;
  for (double d : {+1.0, -1.0}) {
    for (double ext : {0.01, 0.05, 0.06, 0.2, 0.8}) {
      const double link = 0.2, motor = n * (link + d * ext);
      const auto V = [&](double l) {
        return CalcUseaTorques(u, n, d, l, 0.0, motor, 0.0).potential_energy_j;
      };
      const double numeric = -(V(link + h) - V(link - h)) / (2 * h);
      // Central difference error h^2 V''' / 6 is zero for a quadratic; round-off ~1e-16/h.
      EXPECT_NEAR(numeric, CalcUseaTorques(u, n, d, link, 0.0, motor, 0.0).link_torque_nm, 1e-6);
    }
  }
}

TEST_F(UseaTest, StaticExtensionInvertsTheStaticCurve) {
  for (double d : {+1.0, -1.0}) {
    for (double loading = -15.0; loading <= 40.0; loading += 0.37) {
      const double torque = d * loading;
      const double ext = StaticUseaExtension(u, d, torque);
      const UseaTorques t = At(d, ext, 0.0);
      EXPECT_NEAR(t.link_torque_nm, torque, 1e-9) << "direction " << d << " loading " << loading;
    }
    // At exactly the pretension the curve has its knee: ext = theta_p from both formulas.
    EXPECT_NEAR(StaticUseaExtension(u, d, d * u.pretension_torque_nm), theta_p(), kAngleTol_rad);
    EXPECT_NEAR(StaticUseaExtension(u, d, 0.0), UnloadedUseaExtension(u), kAngleTol_rad);
  }
}

}  // namespace
}  // namespace kurmet::plant
