// A calibration as a job: its result holds what it fitted (the truth that made the log,
// within 5 %), and a plant file that loads with the fitted values in place; stopped in the
// middle and resumed on the same store, it ends as the same job run whole, to the bit, with
// each evaluation (and its residuals) recorded once.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <cstring>
#include <filesystem>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tuner/drop_log.hpp"
#include "tuner/job_manager.hpp"

#include "tests/tuner/wait_done.hpp"

namespace kurmet::tuner {
namespace {

using namespace std::chrono_literals;

constexpr double kTruePretension = 2.4;  // the nominal plant has 2 N m (Table A.7)

const std::string& TruthLog() {
  static const std::string log = [] {
    plant::PlantParameters truth = plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
    truth.usea.pretension_torque_nm = kTruePretension;
    control::DropSpec drop;
    drop.duration_s = 1.0;
    return SimulateDropLog(std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(truth)),
                           plant::NamedIntegrator("default"), drop, 1.0, 11);
  }();
  return log;
}

JobSpec CalibrationSpec(int evaluations) {
  JobSpec spec;
  spec.kind = "calibrate";
  spec.optimiser.algorithm = "ipopt";
  spec.optimiser.max_evaluations = evaluations;
  spec.optimiser.workers = 2;
  spec.calibration.log_csv = TruthLog();
  spec.calibration.fit = {"usea.pretension_torque_nm", "ground.kinetic_friction"};
  return spec;
}

using testing::WaitDone;

TEST(CalibrationJob, FitsTheLogAndWritesAPlantFileThatLoadsWithTheFittedValues) {
  JobStore store({});
  JobManager jobs(store, {});
  const JobSnapshot done = WaitDone(jobs, jobs.Submit(CalibrationSpec(60), "").job.number);
  ASSERT_EQ(done.job.state, JobState::kSucceeded) << done.job.error;
  const auto r = nlohmann::json::parse(done.job.result_json);
  const auto& tau = r.at("fitted").at("usea.pretension_torque_nm");
  EXPECT_NEAR(tau.at("value").get<double>(), kTruePretension, 0.05 * kTruePretension);
  EXPECT_EQ(tau.at("start").get<double>(), 2.0);
  EXPECT_TRUE(tau.at("identifiable").get<bool>()) << tau.at("why");
  EXPECT_LE(tau.at("ci95")[0].get<double>(), tau.at("value").get<double>());
  EXPECT_GT(r.at("residual_rms").get<double>(), 0.9);  // the noise put in: one resolution
  const plant::PlantParameters fitted =
      plant::ParsePlantParameters(r.at("plant_yaml").get<std::string>(), "plant_yaml");
  EXPECT_EQ(fitted.usea.pretension_torque_nm, tau.at("value").get<double>());
  EXPECT_EQ(fitted.ground.kinetic_friction,
            r.at("fitted").at("ground.kinetic_friction").at("value").get<double>());
  EXPECT_EQ(fitted.usea.spring_stiffness_nm_rad, 30.0);  // what was not fitted is as it was
}

TEST(CalibrationJob, AStoppedAndResumedJobEndsAsTheWholeJobWithItsResidualsReplayed) {
  KURMET_RELEASE_ONLY("JobManager's resume test");
  constexpr int kBudget = 40;
  JobSnapshot whole;
  {
    JobStore store({});
    JobManager jobs(store, {});
    whole = WaitDone(jobs, jobs.Submit(CalibrationSpec(kBudget), "").job.number);
    ASSERT_EQ(whole.job.state, JobState::kSucceeded) << whole.job.error;
  }
  const auto dir = testing::MakeTemporaryDirectory("calibration-job");
  const auto path = dir / "tuner.sqlite";
  const testing::StoppedJob stopped =
      testing::SubmitAndStopAfter(path, CalibrationSpec(kBudget), 10);
  ASSERT_TRUE(stopped.running);
  const long number = stopped.number;
  const int recorded_at_stop = stopped.recorded;
  ASSERT_LT(recorded_at_stop, kBudget);
  JobStore store(path);
  {
    const auto recorded = store.Evaluations(number);
    ASSERT_FALSE(recorded.empty());
    EXPECT_GT(recorded.front().evaluation.residuals.size(), 1000u);  // stored with each
  }
  JobManager jobs(store, {});
  const JobSnapshot resumed = WaitDone(jobs, number);
  ASSERT_EQ(resumed.job.state, JobState::kSucceeded) << resumed.job.error;
  EXPECT_EQ(resumed.evaluations_replayed, recorded_at_stop);
  const auto a = nlohmann::json::parse(whole.job.result_json);
  const auto b = nlohmann::json::parse(resumed.job.result_json);
  EXPECT_EQ(a.at("best_params"), b.at("best_params"));
  EXPECT_EQ(a.at("best_index"), b.at("best_index"));
  EXPECT_EQ(a.at("fitted"), b.at("fitted"));
  EXPECT_EQ(a.at("plant_yaml"), b.at("plant_yaml"));
  EXPECT_EQ(static_cast<int>(store.Evaluations(number).size()), b.at("evaluations").get<int>());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kurmet::tuner
