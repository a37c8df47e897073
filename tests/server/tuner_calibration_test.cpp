// Calibration through TunerService: a job fitted to a logged drop reports its fitted values
// and the fitted plant file in its TuningResult, and its metadata names the log by size;
// bad calibration specs are INVALID_ARGUMENT naming the request field and what is allowed.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include <cmath>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tests/server/in_process_server.hpp"
#include "tests/server/job_support.hpp"
#include "tuner/drop_log.hpp"

namespace kurmet::testing {
namespace {

class TunerCalibrationTest : public InProcessServerTest {
 protected:
  std::unique_ptr<v1::TunerService::Stub> tuner_ =
      v1::TunerService::NewStub(runtime_.InProcessChannel());

  // A drop logged on the nominal plant with the pretension at 2.4 N m (the plant's 2).
  static const std::string& Log() {
    static const std::string log = [] {
      plant::PlantParameters truth = plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
      truth.usea.pretension_torque_nm = 2.4;
      control::DropSpec drop;
      drop.duration_s = 0.8;
      return tuner::SimulateDropLog(
          std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(truth)),
          plant::NamedIntegrator("default"), drop, 1.0, 5);
    }();
    return log;
  }
  static v1::SubmitJobRequest Request() {
    v1::SubmitJobRequest r;
    v1::CalibrationSpec& c = *r.mutable_spec()->mutable_calibrate();
    c.set_log_csv(Log());
    c.add_fit("usea.pretension_torque_nm");
    r.mutable_spec()->set_max_evaluations(40);
    return r;
  }
  // The refusal's field and message.
  std::pair<std::string, std::string> Refused(const v1::SubmitJobRequest& request) {
    google::longrunning::Operation op;
    const grpc::Status s = SubmitJob(*tuner_, request, op);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    return {ErrorInfoOf(s).metadata["field"], s.error_message()};
  }
};

TEST_F(TunerCalibrationTest, AJobReportsTheFittedValuesAndTheFittedPlantFile) {
  KURMET_RELEASE_ONLY(
      "tuner.CalibrationJob.FitsTheLogAndWritesAPlantFileThatLoadsWithTheFittedValues");
  google::longrunning::Operation op;
  ASSERT_TRUE(SubmitJob(*tuner_, Request(), op).ok());
  op = WaitJobDone(*tuner_, op.name());
  const v1::TuningMetadata m = MetadataOf(op);
  ASSERT_EQ(m.state(), v1::JOB_STATE_SUCCEEDED) << op.DebugString().substr(0, 2000);
  EXPECT_EQ(m.spec().algorithm(), "ipopt");  // the kind's default
  EXPECT_EQ(m.spec().calibrate().log_csv(), "(" + std::to_string(Log().size()) + " bytes)");
  const v1::TuningResult r = ResultOf(op);
  ASSERT_EQ(r.fitted_size(), 1);
  EXPECT_EQ(r.fitted(0).key(), "usea.pretension_torque_nm");
  EXPECT_NEAR(r.fitted(0).value(), 2.4, 0.05 * 2.4);
  EXPECT_EQ(r.fitted(0).start(), 2.0);
  EXPECT_LT(r.fitted(0).ci95_low(), r.fitted(0).ci95_high());
  EXPECT_GT(r.residual_rms(), 0.0);
  const plant::PlantParameters fitted = plant::ParsePlantParameters(r.plant_yaml(), "plant_yaml");
  EXPECT_EQ(fitted.usea.pretension_torque_nm, r.fitted(0).value());
}

TEST_F(TunerCalibrationTest, BadSpecsNameTheirFieldAndWhatIsAllowed) {
  auto r = Request();
  r.mutable_spec()->mutable_calibrate()->clear_log_csv();
  EXPECT_EQ(Refused(r).first, "spec.calibrate.log_csv");

  // A NaN in the boom's elevation on the log's third row (line 4).
  r = Request();
  std::string log = Log();
  std::size_t line = 0;
  for (int k = 0; k < 3; ++k) line = log.find('\n', line) + 1;
  std::size_t cell = line;
  for (int comma = 0; comma < 5; ++comma) cell = log.find(',', cell) + 1;
  log.replace(cell, log.find(',', cell) - cell, "nan");
  r.mutable_spec()->mutable_calibrate()->set_log_csv(log);
  auto [field, message] = Refused(r);
  EXPECT_EQ(field, "spec.calibrate.log_csv");
  EXPECT_NE(message.find("line 4, column 'boom_elevation_rad': 'nan' is not a finite number"),
            std::string::npos)
      << message;

  r = Request();
  r.mutable_spec()->mutable_calibrate()->add_fit("ground.friction");
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.calibrate.fit");
  EXPECT_NE(message.find("'ground.friction' is not a parameter"), std::string::npos) << message;

  r = Request();
  r.mutable_spec()->mutable_calibrate()->set_torso_height_m(5.0);
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.calibrate.torso_height_m");
  EXPECT_NE(message.find("allowed range"), std::string::npos) << message;

  r = Request();
  r.mutable_spec()->mutable_calibrate()->set_thigh_deg(std::nan(""));
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.calibrate.thigh_deg");
  EXPECT_NE(message.find("allowed range"), std::string::npos) << message;

  r = Request();
  r.mutable_spec()->mutable_calibrate()->set_stride(5000);
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.calibrate.stride");
  EXPECT_NE(message.find("[1, 1000]"), std::string::npos) << message;

  r = Request();
  r.mutable_spec()->mutable_calibrate()->add_plant_set("ground.kinetic_friction=banana");
  EXPECT_EQ(Refused(r).first, "spec.calibrate.plant_set");

  r = Request();
  r.mutable_spec()->mutable_calibrate()->set_log_csv(
      std::string(3u << 20 | 1u << 19, 'x'));  // 3.5 MiB, within gRPC's 4
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.calibrate.log_csv");
  EXPECT_NE(message.find("at most 3145728"), std::string::npos) << message;
}

}  // namespace
}  // namespace kurmet::testing
