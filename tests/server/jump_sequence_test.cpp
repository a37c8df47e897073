// The jump kind through RunSequence in-process: one JumpStep update per hop, then a
// JumpResult whose steps are those streamed and whose summary is theirs; specs refused with
// the field and its range; a joint deep in its hard stop ends the call as a controller
// fault, the robot idle again.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "control/jump/jump_parameters.hpp"
#include "tests/server/client_support.hpp"
#include "tests/server/in_process_server.hpp"

namespace kurmet::testing {
namespace {

v1::RunSequenceRequest JumpRequest(const std::string& launch, bool primary, bool recovery) {
  v1::RunSequenceRequest request;
  v1::JumpSpec* jump = request.mutable_spec()->mutable_jump();
  jump->set_launch(launch);
  jump->set_primary(primary);
  jump->set_recovery(recovery);
  return request;
}

// The shipped jump parameters with one text replaced.
std::string ShippedParamsWith(const std::string& from, const std::string& to) {
  std::ifstream in(control::DefaultJumpParametersPath());
  std::ostringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto at = yaml.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the jump file");
  return yaml.replace(at, from.size(), to);
}

class JumpSequence : public InProcessServerTest {};

TEST_F(JumpSequence, StreamsOneStepPerHopThenTheResult) {
  const SequenceCall call = CallSequence(*robot_, JumpRequest("drop", true, true));
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  ASSERT_TRUE(call.has_result);
  std::vector<v1::JumpStep> streamed;
  for (const v1::SequenceUpdate& update : call.updates) {
    if (update.has_jump_step()) streamed.push_back(update.jump_step());
  }
  const v1::JumpResult& r = call.result.jump();
  ASSERT_EQ(streamed.size(), 2u);
  ASSERT_EQ(r.steps_size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(streamed[i], r.steps(i)));
  }
  EXPECT_EQ(r.steps(0).role(), "primary");
  EXPECT_EQ(r.steps(1).role(), "recovery");
  // Sec. 5.2: above 0.75 m from a 0.55 m drop; the recovery about 15 cm lower.
  EXPECT_GT(r.primary_height_m(), 0.75);
  EXPECT_EQ(r.primary_height_m(), r.steps(0).height_m());
  EXPECT_LT(r.recovery_tof_height_m(), r.primary_height_m() - 0.10);
  EXPECT_EQ(r.launch_height_m(), 0.55);
  EXPECT_EQ(r.launch_velocity_m_s(), 0.0);
  // The summary is the steps': the largest current, the smallest margins, any flag.
  EXPECT_EQ(r.peak_current_a(), std::max(r.steps(0).peak_current_a(), r.steps(1).peak_current_a()));
  EXPECT_EQ(r.smallest_knee_margin_rad(),
            std::min(r.steps(0).smallest_knee_margin_rad(), r.steps(1).smallest_knee_margin_rad()));
  EXPECT_EQ(r.joint_limit_contact(),
            r.steps(0).joint_limit_contact() || r.steps(1).joint_limit_contact());
  // Table 5.1's thrusts, Eq. 3.1-3.2: thigh 145 + 5, shank 68 - 10.
  EXPECT_EQ(r.steps(0).thigh_thrust_motor_rad(), 150.0);
  EXPECT_EQ(r.steps(1).shank_thrust_motor_rad(), 58.0);
}

TEST_F(JumpSequence, TheRecoveryAloneAndAJumpParameterFile) {
  // The recovery jump alone from the drop: its thrust from the file given, no primary.
  v1::RunSequenceRequest request = JumpRequest("drop", false, true);
  request.mutable_spec()->mutable_jump()->set_params_yaml(
      ShippedParamsWith("thrust_comm_motor_rad: 68.0", "thrust_comm_motor_rad: 60.0"));
  const SequenceCall call = CallSequence(*robot_, request);
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  const v1::JumpResult& r = call.result.jump();
  ASSERT_EQ(r.steps_size(), 1);
  EXPECT_EQ(r.steps(0).role(), "recovery");
  EXPECT_EQ(r.steps(0).thigh_thrust_motor_rad(), 70.0);  // 60 + 10
  EXPECT_TRUE(std::isnan(r.primary_height_m()));
  EXPECT_EQ(r.recovery_tof_height_m(), r.steps(0).height_m());
}

TEST_F(JumpSequence, InvalidSpecsNameTheFieldAndItsRange) {
  struct Case {
    v1::RunSequenceRequest request;
    std::vector<std::string> expected;  // each in the status message
  };
  std::vector<Case> cases;
  cases.push_back(
      {JumpRequest("sideways", true, false), {"spec.jump.launch", "drop, ground, hopping"}});
  cases.push_back({JumpRequest("drop", false, false), {"spec.jump.primary", "recovery"}});
  Case nan{JumpRequest("drop", true, false),
           {"spec.jump.params_yaml", "primary.thrust_comm_motor_rad", "[-200, 200]"}};
  nan.request.mutable_spec()->mutable_jump()->set_params_yaml(
      ShippedParamsWith("thrust_comm_motor_rad: 145.0", "thrust_comm_motor_rad: .nan"));
  cases.push_back(nan);
  Case missing{JumpRequest("drop", true, false),
               {"spec.jump.params_yaml", "launch_height_m: missing", "[0.5, 0.8]"}};
  missing.request.mutable_spec()->mutable_jump()->set_params_yaml(
      ShippedParamsWith("launch_height_m: 0.55", ""));
  cases.push_back(missing);
  Case hops{JumpRequest("hopping", true, true), {"spec.jump.hops_before", "[1, 100]"}};
  hops.request.mutable_spec()->mutable_jump()->set_hops_before(0);
  cases.push_back(hops);
  Case height{JumpRequest("hopping", true, true),
              {"spec.jump.hopping_height_m", "0.7", "[0.54, 0.62]"}};
  height.request.mutable_spec()->mutable_jump()->set_hopping_height_m(0.7);
  cases.push_back(height);
  for (const Case& c : cases) ExpectRefused(c.request, c.expected);
}

TEST_F(JumpSequence, AKneeDeepInItsHardStopEndsTheCallAsAControllerFault) {
  // Dropped from 0.80 m onto a knee bent further than Table 5.1's (the primary's shank
  // touchdown deflection 0.45 rad, not 0.40), the primary jump drives the knee more than
  // safety.joint_limit_fault_rad (0.2 rad) into its stop: a controller fault. (With 0.40 rad
  // the knee reaches 0.196 rad.)
  v1::RunSequenceRequest request = JumpRequest("drop", true, true);
  std::string params = ShippedParamsWith("launch_height_m: 0.55", "launch_height_m: 0.80");
  const std::string primary = "touchdown_deflection_rad: {thigh: 0.35, shank: 0.40}";
  params.replace(params.find(primary, params.find("\nprimary:")), primary.size(),
                 "touchdown_deflection_rad: {thigh: 0.35, shank: 0.45}");
  request.mutable_spec()->mutable_jump()->set_params_yaml(params);
  const SequenceCall call = CallSequence(*robot_, request);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INTERNAL) << call.status.error_message();
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "CONTROLLER_FAULT");
  EXPECT_NE(call.status.error_message().find("left knee"), std::string::npos)
      << call.status.error_message();
  ASSERT_TRUE(call.has_result) << "what was reached is reported before the fault";
  const v1::JumpResult& r = call.result.jump();
  EXPECT_EQ(r.steps_size(), 0);
  EXPECT_TRUE(std::isnan(r.primary_height_m()));
  // The primary jump the fault cut short counts as far as it came: its knee beyond the
  // fault depth, contact, launched from the 0.80 m held start.
  EXPECT_LT(r.smallest_knee_margin_rad(), -0.2);
  EXPECT_TRUE(r.joint_limit_contact());
  EXPECT_EQ(r.launch_height_m(), 0.80);
  // The robot is idle again with the fault recorded; a new sequence may run.
  const v1::RobotStatus status = GetStatus(*robot_);
  EXPECT_EQ(status.motion_state(), v1::MOTION_STATE_IDLE);
  EXPECT_NE(status.last_fault().message().find("safety.joint_limit_fault_rad"), std::string::npos)
      << status.last_fault().message();
}

}  // namespace
}  // namespace kurmet::testing
