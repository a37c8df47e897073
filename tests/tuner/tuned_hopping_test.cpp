// The tuned hopping state machines shipped with their rulebases (docs/CONTROL.md §4): the
// default, tuned for range (configs/control/hopping.yaml with configs/rulebase/nominal.json),
// hops steadily over the whole of Table 3.3's h_o span, which Table 3.2's values
// (hopping-table-3-2.yaml) do not; the efficient one (hopping-efficient.yaml with
// efficient.json) holds 0.58 m with less thrust than Table 3.2's; each, hopping Table 4.1
// with its own rulebase and adaptation from none, keeps Sec. 4.4's bounds, and the default
// keeps them on Table 4.3 after two adapted runs (which Table 3.2's values do not).
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include "control/fuzzy/rulebase_file.hpp"
#include "control/hopping/fuzzy_hop.hpp"
#include "control/runner.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/simulated_robot.hpp"
#include "tuner/hop_tuning.hpp"

namespace kurmet::tuner {
namespace {

std::shared_ptr<const plant::PlantModel> TunedModel() {
  return std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
}

Evaluation Swept(const std::string& hopping_file) {
  HopTuningSettings s;
  s.model = TunedModel();
  s.integrator = plant::NamedIntegrator("default");
  s.baseline = control::LoadHoppingParameters(plant::FindConfigFile(hopping_file));
  const HopTuningProblem problem(s);
  return problem.Evaluate(problem.start(), 1);
}

TEST(TunedHopping, TheShippedMachineHopsSteadilyOverTable33sHeights) {
  KURMET_RELEASE_ONLY("tuner.HopTuningJob's sweep and control.FuzzyHopping");
  const Evaluation shipped = Swept("control/hopping.yaml");
  const Evaluation table32 = Swept(control::kTable32HoppingConfigFile);
  ASSERT_TRUE(shipped.ok && table32.ok) << shipped.failure << table32.failure;
  EXPECT_LE(Violation(shipped), 0.0);
  // Table 3.3's h_o centres span 0.54-0.62 m: the rulebase's range.
  EXPECT_LE(MetricValue(shipped, "stable_height_low_m"), 0.54);
  EXPECT_GE(MetricValue(shipped, "stable_height_high_m"), 0.62);
  EXPECT_GT(MetricValue(table32, "stable_height_low_m"), 0.54);
  EXPECT_LT(MetricValue(table32, "stable_height_high_m"), 0.62);
}

TEST(TunedHopping, TheEfficientMachineHolds058MWithLessThrust) {
  KURMET_RELEASE_ONLY("tuner.HopTuningJob's sweep and control.FuzzyHopping");
  const Evaluation table32 = Swept(control::kTable32HoppingConfigFile);
  const Evaluation efficient = Swept("control/hopping-efficient.yaml");
  ASSERT_TRUE(table32.ok && efficient.ok) << table32.failure << efficient.failure;
  EXPECT_LE(Violation(efficient), 0.0);
  EXPECT_LT(MetricValue(efficient, "thrust_at_reference_motor_rad"),
            0.8 * MetricValue(table32, "thrust_at_reference_motor_rad"));
}

TEST(TunedHopping, EachMachineWithItsRulebaseKeepsSec44sBoundsOnTable41) {
  KURMET_RELEASE_ONLY("tuner.HopTuningJob's sweep and control.FuzzyHopping");
  const auto model = TunedModel();
  for (const auto& [hopping, rulebase_file] :
       {std::pair{"control/hopping-efficient.yaml", "rulebase/efficient.json"},
        std::pair{"control/hopping.yaml", "rulebase/nominal.json"}}) {
    SCOPED_TRACE(hopping);
    const control::HoppingParameters params =
        control::LoadHoppingParameters(plant::FindConfigFile(hopping));
    const control::fuzzy::Rulebase rulebase =
        control::fuzzy::ReadRulebaseFile(plant::FindConfigFile(rulebase_file));
    control::FuzzyHopSettings settings;
    settings.profile =
        control::LoadHopProfile(plant::FindConfigFile("profiles/table-4-1.yaml"), {});
    settings.adapt = true;
    control::FuzzyHopController hop(params, *model, rulebase,
                                    control::fuzzy::Adaptation(rulebase.centres()), settings);
    plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
    const control::RunResult run = control::RunController(robot, *model, hop);
    ASSERT_EQ(run.end, control::RunResult::End::kCompleted) << run.message;
    const control::HopRunSummary s = control::SummarizeHops(hop.hops());
    ASSERT_EQ(s.hops, 30);
    // Sec. 4.4: steady hops within 1 cm and 2.5 cm/s, transitions within 5 cm/s.
    EXPECT_LE(s.steady_max_height_error_m, 0.01);
    EXPECT_LE(s.steady_max_velocity_error_m_s, 0.025);
    EXPECT_LE(s.transition_max_velocity_error_m_s, 0.05);
  }
}

TEST(TunedHopping, TheShippedMachineKeepsSec44sBoundsOnTable43AfterTwoAdaptedRuns) {
  KURMET_RELEASE_ONLY("FuzzyHopping");
  // Table 4.3's profile (55 hops over five heights and velocities) twice with adaptation, the
  // second from the first's: Sec. 4.4's bounds on the second, as the thesis measured it.
  const auto model = TunedModel();
  const control::HoppingParameters params =
      control::LoadHoppingParameters(plant::FindConfigFile("control/hopping.yaml"));
  const control::fuzzy::Rulebase rulebase =
      control::fuzzy::ReadRulebaseFile(plant::FindConfigFile("rulebase/nominal.json"));
  control::FuzzyHopSettings settings;
  settings.profile = control::LoadHopProfile(plant::FindConfigFile("profiles/table-4-3.yaml"), {});
  settings.adapt = true;
  control::fuzzy::Adaptation adaptation(rulebase.centres());
  control::HopRunSummary s;
  for (int run = 1; run <= 2; ++run) {
    control::FuzzyHopController hop(params, *model, rulebase, adaptation, settings);
    plant::SimulatedRobot robot(model, plant::NamedIntegrator("default"));
    const control::RunResult ran = control::RunController(robot, *model, hop);
    ASSERT_EQ(ran.end, control::RunResult::End::kCompleted) << "run " << run << ": " << ran.message;
    adaptation = hop.adaptation();
    s = control::SummarizeHops(hop.hops());
  }
  ASSERT_EQ(s.hops, 55);
  EXPECT_LE(s.steady_max_height_error_m, 0.01);
  EXPECT_LE(s.steady_max_velocity_error_m_s, 0.025);
  EXPECT_LE(s.transition_max_velocity_error_m_s, 0.05);
}

}  // namespace
}  // namespace kurmet::tuner
