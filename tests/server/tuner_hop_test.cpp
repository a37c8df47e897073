// Hop tuning through TunerService: a hop job's metadata holds its spec with the defaults
// filled in, its TuningResult the thrust at the reference height and the stable span (the
// best's and the baseline's) and the tuned hopping file, which loads; bad hop specs are
// INVALID_ARGUMENT naming the request field and what is allowed.
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include "control/fuzzy/atomic_file.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "plant/plant_yaml_edit.hpp"
#include "tests/server/in_process_server.hpp"
#include "tests/server/job_support.hpp"

namespace kurmet::testing {
namespace {

class TunerHopTest : public InProcessServerTest {
 protected:
  std::unique_ptr<v1::TunerService::Stub> tuner_ =
      v1::TunerService::NewStub(runtime_.InProcessChannel());

  // Three levels around the shipped machine's 0.58 m (about 42 motor rad), three evaluations
  // of COBYLA from the shipped values.
  static v1::SubmitJobRequest Request() {
    v1::SubmitJobRequest r;
    v1::HopTuningSpec& h = *r.mutable_spec()->mutable_hop();
    for (double v : {50.0, 60.0, 70.0}) h.add_thrust_levels_motor_rad(v);
    r.mutable_spec()->set_max_evaluations(3);
    return r;
  }
  std::pair<std::string, std::string> Refused(const v1::SubmitJobRequest& request) {
    google::longrunning::Operation op;
    const grpc::Status s = SubmitJob(*tuner_, request, op);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    return {ErrorInfoOf(s).metadata["field"], s.error_message()};
  }
};

TEST_F(TunerHopTest, AJobReportsTheThrustTheSpanAndATunedHoppingFile) {
  KURMET_RELEASE_ONLY("tuner.HopTuningJob.TheResultsHoppingFileLoadsWithTheBestValuesInPlace");
  google::longrunning::Operation op;
  ASSERT_TRUE(SubmitJob(*tuner_, Request(), op).ok());
  op = WaitJobDone(*tuner_, op.name());
  const v1::TuningMetadata m = MetadataOf(op);
  ASSERT_EQ(m.state(), v1::JOB_STATE_SUCCEEDED) << op.DebugString().substr(0, 2000);
  EXPECT_EQ(m.kind(), "hop");
  EXPECT_EQ(m.spec().algorithm(), "cobyla");
  EXPECT_EQ(m.spec().hop().objective(), "efficiency");
  EXPECT_EQ(m.spec().hop().reference_height_m(), 0.58);
  const v1::TuningResult r = ResultOf(op);
  EXPECT_EQ(r.evaluations(), 3);
  ASSERT_TRUE(r.constraints_ok());
  EXPECT_TRUE(r.baseline_constraints_ok());
  // The shipped machine holds 0.58 m with a common thrust between the 50 and 60 of the
  // levels whose hops bracket it (docs/CONTROL.md §4's sweep: 0.547 m and 0.583 m).
  EXPECT_GT(r.baseline_thrust_at_reference_motor_rad(), 50.0);
  EXPECT_LT(r.baseline_thrust_at_reference_motor_rad(), 60.0);
  EXPECT_LE(r.thrust_at_reference_motor_rad(), r.baseline_thrust_at_reference_motor_rad());
  EXPECT_GT(r.stable_height_span_m(), 0.0);
  ASSERT_FALSE(r.params_yaml().empty());
  const control::HoppingParameters tuned =
      control::ParseHoppingParameters(r.params_yaml(), "params_yaml");
  ASSERT_EQ(r.best_params_size(), 8);
  EXPECT_EQ(r.best_params(0).name(), "touchdown_deflection_rad");
  EXPECT_EQ(tuned.state_machine.touchdown_deflection_rad.thigh, r.best_params(0).value());
  EXPECT_EQ(tuned.state_machine.pre_tof_time_s, r.best_params(7).value());
}

TEST_F(TunerHopTest, BadSpecsNameTheirFieldAndWhatIsAllowed) {
  auto r = Request();
  r.mutable_spec()->mutable_hop()->set_objective("speed");
  auto [field, message] = Refused(r);
  EXPECT_EQ(field, "spec.hop.objective");
  EXPECT_NE(message.find("not one of efficiency, range"), std::string::npos) << message;

  r = Request();
  r.mutable_spec()->mutable_hop()->set_reference_height_m(2.0);
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.hop.reference_height_m");
  EXPECT_NE(message.find("[0.45, 0.8] m"), std::string::npos) << message;

  r = Request();
  r.mutable_spec()->mutable_hop()->add_thrust_levels_motor_rad(std::nan(""));
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.hop.thrust_levels_motor_rad");
  EXPECT_NE(message.find("level 4: nan is not within [0, 200] motor rad"), std::string::npos)
      << message;

  r = Request();
  r.mutable_spec()->mutable_hop()->set_params_yaml(
      plant::EditYamlValues(control::fuzzy::ReadWholeFile(control::DefaultHoppingConfigPath()),
                            "hopping", {{"state_machine.thrust_time_s", "-1"}}));
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.hop.params_yaml");
  EXPECT_NE(message.find("state_machine.thrust_time_s: -1 is outside the allowed range [0.001, 2]"),
            std::string::npos)
      << message;

  r = Request();
  r.mutable_spec()->add_extra_objectives("primary_height_m");  // a jump's metric
  r.mutable_spec()->set_algorithm("nsga2");
  r.mutable_spec()->set_max_evaluations(24);
  std::tie(field, message) = Refused(r);
  EXPECT_EQ(field, "spec.extra_objectives");
  EXPECT_NE(message.find("stable_height_span_m"), std::string::npos) << message;
}

}  // namespace
}  // namespace kurmet::testing
