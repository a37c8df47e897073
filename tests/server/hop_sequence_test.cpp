// The hop kind through RunSequence in-process: one HopRecord update per hop, then a
// HopResult whose records are those streamed; specs refused with the field and its range;
// a run that ends in a controller fault still reports the hops made.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "control/fuzzy/atomic_file.hpp"
#include "control/hopping/hopping_parameters.hpp"

#include <cmath>

#include "control/fuzzy/rulebase_file.hpp"
#include "tests/server/client_support.hpp"
#include "tests/server/in_process_server.hpp"

namespace kurmet::testing {
namespace {

// Every rule with the same outputs: comm 40, diff 7 hops stably near 0.58 m.
std::string UniformRulebaseJson(double comm_motor_rad, double diff_motor_rad) {
  control::fuzzy::Rulebase rulebase(control::fuzzy::MembershipCentres{});
  for (int flat = 0; flat < rulebase.size(); ++flat) {
    rulebase.mutable_rule(flat).outputs = {comm_motor_rad, diff_motor_rad};
  }
  return control::fuzzy::RulebaseToJson(rulebase);
}

v1::RunSequenceRequest HopRequest(const std::vector<std::array<double, 3>>& segments,
                                  const std::string& rulebase_json) {
  v1::RunSequenceRequest request;
  v1::HopSpec* hop = request.mutable_spec()->mutable_hop();
  for (const auto& [hops, height_m, velocity_m_s] : segments) {
    v1::HopSegment* s = hop->add_segments();
    s->set_hops(static_cast<int>(hops));
    s->set_height_m(height_m);
    s->set_velocity_m_s(velocity_m_s);
  }
  hop->set_rulebase_json(rulebase_json);
  return request;
}

class HopSequence : public InProcessServerTest {};

TEST_F(HopSequence, StreamsOneRecordPerHopThenTheResult) {
  v1::RunSequenceRequest request =
      HopRequest({{2, 0.58, 0.0}, {1, 0.57, 0.0}}, UniformRulebaseJson(59, 6));
  request.mutable_spec()->mutable_hop()->set_adapt(true);
  const SequenceCall call = CallSequence(*robot_, request);
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  ASSERT_TRUE(call.has_result);
  std::vector<v1::HopRecord> streamed;
  for (const v1::SequenceUpdate& update : call.updates) {
    if (update.has_hop()) {
      EXPECT_FALSE(call.updates.back().has_hop()) << "the result comes last";
      streamed.push_back(update.hop());
    }
  }
  ASSERT_EQ(streamed.size(), 3u);
  const v1::HopResult& result = call.result.hop();
  ASSERT_EQ(result.hops_size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(streamed[i].index(), i + 1);
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(streamed[i], result.hops(i)))
        << "hop " << i + 1;
  }
  EXPECT_DOUBLE_EQ(result.hops(2).desired_height_m(), 0.57);
  EXPECT_NEAR(result.hops(0).height_m(), 0.58, 0.03);
  EXPECT_EQ(result.summary().hops(), 3);
  EXPECT_NE(result.adaptation_json().find("kurmet.adaptation"), std::string::npos);
  // The events of three hops: touchdown, lift-off, TOF each.
  EXPECT_EQ(call.result.events_size(), 9);
}

TEST_F(HopSequence, InvalidSpecsNameTheFieldAndItsRange) {
  const std::string rulebase = UniformRulebaseJson(40, 7);
  struct Case {
    v1::RunSequenceRequest request;
    std::vector<std::string> expected;  // each in the status message
  };
  std::vector<Case> cases;
  cases.push_back(
      {HopRequest({{2, std::nan(""), 0.0}}, rulebase), {"spec.hop.segments[0].height_m"}});
  cases.push_back({HopRequest({{2, 0.58, 0.0}, {1, 0.70, 0.0}}, rulebase),
                   {"spec.hop.segments[1].height_m", "0.7", "[0.54, 0.62]"}});
  cases.push_back({HopRequest({{0, 0.58, 0.0}}, rulebase), {"spec.hop.segments[0].hops"}});
  cases.push_back(
      {HopRequest({{1, 0.58, 0.0}}, "{\"format\": "), {"spec.hop.rulebase_json", "JSON"}});
  cases.push_back({HopRequest({}, rulebase), {"spec.hop.segments"}});
  // A hopping configuration that is not one (the shipped one with T_thr out of range).
  v1::RunSequenceRequest bad_hopping = HopRequest({{1, 0.58, 0.0}}, rulebase);
  std::string hopping = control::fuzzy::ReadWholeFile(control::DefaultHoppingConfigPath());
  const std::size_t thrust = hopping.find("thrust_time_s: ");
  hopping.replace(thrust, hopping.find(' ', thrust + 15) - thrust, "thrust_time_s: 7");
  bad_hopping.mutable_spec()->mutable_hop()->set_hopping_yaml(hopping);
  cases.push_back(
      {bad_hopping, {"spec.hop.hopping_yaml", "state_machine.thrust_time_s", "[0.001, 2]"}});
  for (const Case& c : cases) ExpectRefused(c.request, c.expected);
}

TEST_F(HopSequence, AControllerFaultStillReportsTheHopsMade) {
  // Differential thrust only (thigh +60, shank -60 rad): the first hop lands the torso
  // below the fall height; the run ends as a controller fault with the motors holding,
  // after a result with the hops it made.
  const SequenceCall call =
      CallSequence(*robot_, HopRequest({{3, 0.58, 0.0}}, UniformRulebaseJson(0, 60)));
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INTERNAL) << call.status.error_message();
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "CONTROLLER_FAULT");
  ASSERT_TRUE(call.has_result) << "the hops made are reported before the fault";
  int streamed = 0;
  for (const v1::SequenceUpdate& update : call.updates) streamed += update.has_hop() ? 1 : 0;
  EXPECT_LT(call.result.hop().hops_size(), 3);
  EXPECT_NE(call.status.error_message().find("fall"), std::string::npos)
      << call.status.error_message();
  EXPECT_EQ(call.result.hop().hops_size(), streamed);
  EXPECT_FALSE(call.result.hop().adaptation_json().empty());
}

}  // namespace
}  // namespace kurmet::testing
