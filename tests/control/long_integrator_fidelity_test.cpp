// Hopping on the default integrator has the statistics of hopping on the reference one
// (Dormand-Prince 5(4), rtol 1e-10): 30 fuzzy-controlled hops at the cell of the range where
// RK4 at 1 ms throughout scatters the hop velocity most beyond the reference
// (docs/PERFORMANCE.md §1). Each hop's chaos makes the two runs' hops differ one by one, so the
// means and standard deviations over hops 13-30 are compared. Label "long".
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/simulated_robot.hpp"

namespace kurmet::control {
namespace {

struct VelocityStatistics {
  double mean_m_s = 0;
  double sd_m_s = 0;
};

VelocityStatistics HopVelocities(const std::string& integrator, double height_m,
                                 double velocity_m_s) {
  const auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  const HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  const fuzzy::Rulebase rulebase =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  FuzzyHopSettings settings;
  settings.profile.segments = {{30, height_m, velocity_m_s}};
  FuzzyHopController hop(params, *model, rulebase, fuzzy::Adaptation(rulebase.centres()), settings);
  plant::SimulatedRobot robot(model, plant::NamedIntegrator(integrator));
  const RunResult run = RunController(robot, *model, hop);
  EXPECT_EQ(run.end, RunResult::End::kCompleted) << integrator << ": " << run.message;
  std::vector<double> v;
  for (std::size_t i = 12; i < hop.hops().size(); ++i) v.push_back(hop.hops()[i].velocity_m_s);
  VelocityStatistics s;
  if (v.size() < 2) return s;
  for (double x : v) s.mean_m_s += x / static_cast<double>(v.size());
  for (double x : v) s.sd_m_s += (x - s.mean_m_s) * (x - s.mean_m_s);
  s.sd_m_s = std::sqrt(s.sd_m_s / static_cast<double>(v.size() - 1));
  return s;
}

TEST(IntegratorFidelity, DefaultHopsScatterAsTheReferenceIntegratorsAtTheTopOfTheRange) {
  // At 0.62 m, -0.4 m/s, with the shipped rulebase: the reference's sd 0.55 cm/s, the default's
  // 0.52; RK4 at 1 ms throughout 0.91, its mean 0.79 cm/s off, and it fails both checks. At
  // +0.5 m/s all three scatter below one velocity count (0.4-0.8 cm/s, a count about
  // 0.9 cm/s), so that cell does not tell the integrators apart.
  const VelocityStatistics reference = HopVelocities("reference", 0.62, -0.4);
  const VelocityStatistics tested = HopVelocities("default", 0.62, -0.4);
  EXPECT_GT(reference.sd_m_s, 0.001) << "the reference scatters too: the comparison is fair";
  EXPECT_LT(tested.sd_m_s, 1.5 * reference.sd_m_s);
  EXPECT_NEAR(tested.mean_m_s, reference.mean_m_s, 0.005);
}

}  // namespace
}  // namespace kurmet::control
