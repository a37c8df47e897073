// The shipped rulebase is what `kurmetctl rulebase train` makes: the full 189-rule training
// (Table 3.4, then the hopping-start pass) on the nominal plant, compared with
// configs/rulebase/nominal.json rule by rule. Label "long": about two minutes on two cores.
#include <gtest/gtest.h>

#include <cmath>

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/rulebase_training.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"

namespace kurmet::control {
namespace {

TEST(RulebaseTraining, RetrainingReproducesTheShippedRulebase) {
  const auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  const HoppingParameters params = LoadHoppingParameters(DefaultHoppingConfigPath());
  TrainingSummary summary;
  const fuzzy::Rulebase trained = TrainRulebase(model, plant::NamedIntegrator("default"), params,
                                                TrainingOptions::OnThreads(2), &summary);
  const fuzzy::Rulebase shipped =
      fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  ASSERT_EQ(trained.size(), shipped.size());
  std::printf("  %d of %d rules converged, %d test hops, %.1f s\n", summary.converged,
              summary.rules, summary.test_hops, summary.elapsed_s);
  // The training is deterministic; another CPU's floating point may still move a rule whose
  // test hops sit on a stick-slip threshold, so converged rules are compared to 0.5 rad and
  // the counts to within two rules.
  int converged_shipped = 0, differing = 0;
  for (int flat = 0; flat < trained.size(); ++flat) {
    const fuzzy::Rule& a = trained.rule(flat);
    const fuzzy::Rule& b = shipped.rule(flat);
    ASSERT_TRUE(a.training && b.training);
    converged_shipped += b.training->converged;
    if (!(a.training->converged && b.training->converged)) continue;
    const double d =
        std::max(std::abs(a.outputs.thrust_comm_motor_rad - b.outputs.thrust_comm_motor_rad),
                 std::abs(a.outputs.thrust_diff_motor_rad - b.outputs.thrust_diff_motor_rad));
    if (d > 0.5) {
      ++differing;
      ADD_FAILURE() << "rule " << fuzzy::ToString(trained.Index(flat)) << " differs by " << d
                    << " motor rad";
    }
  }
  EXPECT_NEAR(summary.converged, converged_shipped, 2);
  EXPECT_EQ(differing, 0);
  const int centre = trained.Flat(trained.CentreRule());
  EXPECT_NEAR(trained.rule(centre).outputs.thrust_comm_motor_rad,
              shipped.rule(centre).outputs.thrust_comm_motor_rad, 0.01);
}

}  // namespace
}  // namespace kurmet::control
