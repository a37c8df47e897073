// Units of the server library: the telemetry fan-out, a sequence's stream, the operation
// store, the error details, how a call's end is classified, the owner's accepted
// Operation, and the sequence kinds against the proto.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "control/drop.hpp"
#include "google/rpc/error_info.pb.h"
#include "plant/plant_config.hpp"
#include "server/call_end.hpp"
#include "server/operations.hpp"
#include "server/robot_owner.hpp"
#include "server/sequence_proto.hpp"
#include "server/sequence_stream.hpp"
#include "server/sim_robot_backend.hpp"
#include "server/status_details.hpp"
#include "server/telemetry_hub.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::server {
namespace {

constexpr SampleNeeds kTruth{true, false};
constexpr SampleNeeds kSensors{false, true};

SharedSample MakeSample(double t_s) {
  auto s = std::make_shared<RobotSample>();
  s->t_s = t_s;
  s->ground_truth = plant::PlantSample{};
  return s;
}

TEST(TelemetryHub, ASlowSubscriberLosesItsOldestSamplesAndNeverBlocksThePublisher) {
  TelemetryHub hub;
  auto slow = hub.Subscribe(1, kTruth, 4);
  auto fast = hub.Subscribe(1, kTruth, 1000);
  const auto start = std::chrono::steady_clock::now();
  for (long tick = 0; tick < 100; ++tick)
    hub.Publish(tick, MakeSample(0.001 * static_cast<double>(tick)));
  // 100 publishes with nobody reading: no waiting at all.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(500));
  SharedSample sample;
  std::uint64_t dropped = 0;
  ASSERT_TRUE(slow->Pop(std::chrono::milliseconds(0), &sample, &dropped));
  EXPECT_EQ(dropped, 96u);
  EXPECT_DOUBLE_EQ(sample->t_s, 0.096) << "the newest four are kept";
  int count = 0;
  while (fast->Pop(std::chrono::milliseconds(0), &sample, &dropped)) ++count;
  EXPECT_EQ(count, 100);
  EXPECT_EQ(dropped, 0u);
}

TEST(TelemetryHub, DecimationSourcesAndClose) {
  TelemetryHub hub;
  auto every_tenth = hub.Subscribe(10, kTruth, 100);
  auto sensors = hub.Subscribe(1, kSensors, 100);
  EXPECT_TRUE(hub.NeedsAt(0).ground_truth);
  EXPECT_TRUE(hub.NeedsAt(0).sensors);
  EXPECT_FALSE(hub.NeedsAt(3).ground_truth);
  EXPECT_TRUE(hub.NeedsAt(3).sensors);
  for (long tick = 0; tick < 30; ++tick) hub.Publish(tick, MakeSample(static_cast<double>(tick)));
  SharedSample sample;
  int count = 0;
  while (every_tenth->Pop(std::chrono::milliseconds(0), &sample, nullptr)) ++count;
  EXPECT_EQ(count, 3);
  EXPECT_FALSE(sensors->Pop(std::chrono::milliseconds(0), &sample, nullptr))
      << "a ground-truth-only sample does not serve a sensors subscriber";
  // A released subscription is forgotten; Close ends the others.
  sensors.reset();
  EXPECT_FALSE(hub.NeedsAt(3).sensors);
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    hub.Close();
  });
  EXPECT_FALSE(every_tenth->Pop(std::chrono::seconds(10), &sample, nullptr));
  EXPECT_TRUE(every_tenth->closed());
  closer.join();
  EXPECT_TRUE(hub.Subscribe(1, {}, 1)->closed()) << "a closed hub takes no subscribers";
}

TEST(SequenceStream, EventsAreNeverDroppedSamplesAreBounded) {
  SequenceStream stream(3);
  for (int i = 0; i < 5; ++i) stream.PushSample(MakeSample(i));
  stream.PushEvent({control::HopEvent::Kind::kTouchdown, 0.1, 0.5});
  stream.Finish({});
  std::vector<SequenceStream::Item> items;
  SequenceOutcome outcome;
  EXPECT_TRUE(stream.Wait(std::chrono::milliseconds(0), &items, &outcome));
  ASSERT_EQ(items.size(), 4u);
  EXPECT_DOUBLE_EQ(std::get<SharedSample>(items[0])->t_s, 0) << "a record keeps its beginning";
  EXPECT_TRUE(std::holds_alternative<control::HopEvent>(items[3]));
  EXPECT_EQ(stream.samples_dropped(), 2u);
  EXPECT_FALSE(outcome.error);
}

TEST(StatusDetails, OneErrorInfoWithTheFieldAndTheRange) {
  const auto error =
      InvalidArgumentFromProblems({"torso_height_m: nan is outside the allowed range [0, 2.453] m",
                                   "duration_s: -1 is outside the allowed range [0.001, 600] s"});
  ASSERT_TRUE(error);
  const grpc::Status status = ToGrpcStatus(*error);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("[0, 2.453] m"), std::string::npos);
  google::rpc::Status details;
  ASSERT_TRUE(details.ParseFromString(status.error_details()));
  ASSERT_EQ(details.details_size(), 1);
  EXPECT_EQ(details.details(0).type_url(), "type.googleapis.com/google.rpc.ErrorInfo");
  google::rpc::ErrorInfo info;
  ASSERT_TRUE(details.details(0).UnpackTo(&info));
  EXPECT_EQ(info.reason(), "FIELD_OUT_OF_RANGE");
  EXPECT_EQ(info.domain(), "kurmet.v1");
  EXPECT_EQ(info.metadata().at("field"), "torso_height_m");
  EXPECT_EQ(info.metadata().at("fields"), "torso_height_m,duration_s");
  const ServiceError back = FromRpcStatus(details);
  EXPECT_EQ(back.reason, "FIELD_OUT_OF_RANGE");
  EXPECT_FALSE(InvalidArgumentFromProblems({}));
}

TEST(OperationStore, RecordsPersistAndUnfinishedOnesAreClosedAtLoad) {
  const auto dir = testing::MakeTemporaryDirectory("store");
  std::string done_name, running_name;
  {
    OperationStore store(dir);
    done_name = store.NewName("drop");
    running_name = store.NewName("drop");
    EXPECT_EQ(done_name, "operations/drop-1");
    google::longrunning::Operation op;
    op.set_name(done_name);
    op.set_done(true);
    store.Put(op);
    op.set_name(running_name);
    op.set_done(false);
    store.Put(op);
    EXPECT_EQ(store.List().size(), 2u);
  }
  std::ofstream(dir / "operations" / "garbage.json") << "{not json";
  OperationStore reloaded(dir);
  EXPECT_EQ(reloaded.load_problems().size(), 1u);
  ASSERT_TRUE(reloaded.Get(done_name));
  EXPECT_TRUE(reloaded.Get(done_name)->done());
  const auto closed = reloaded.Get(running_name);
  ASSERT_TRUE(closed);
  EXPECT_TRUE(closed->done());
  EXPECT_EQ(closed->error().code(), static_cast<int>(grpc::StatusCode::ABORTED));
  EXPECT_EQ(reloaded.NewName("drop"), "operations/drop-3");
  EXPECT_TRUE(reloaded.Delete(done_name));
  EXPECT_FALSE(reloaded.Delete(done_name));
  EXPECT_FALSE(std::filesystem::exists(dir / "operations" / "drop-1.json"));
}

TEST(OperationStore, WaitReturnsWhenDoneOrAtTheDeadline) {
  OperationStore store("");
  google::longrunning::Operation op;
  op.set_name(store.NewName("drop"));
  store.Put(op);
  const auto start = std::chrono::system_clock::now();
  auto waited = store.Wait(op.name(), start + std::chrono::milliseconds(50));
  ASSERT_TRUE(waited);
  EXPECT_FALSE(waited->done());
  EXPECT_GE(std::chrono::system_clock::now() - start, std::chrono::milliseconds(45));
  std::thread finisher([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    op.set_done(true);
    store.Put(op);
  });
  waited = store.Wait(op.name(), std::chrono::system_clock::now() + std::chrono::seconds(10));
  finisher.join();
  ASSERT_TRUE(waited);
  EXPECT_TRUE(waited->done());
  EXPECT_FALSE(store.Wait("operations/none", std::chrono::system_clock::now()));
}

TEST(CallEnd, ADeadlineIsToldApartFromACancelHoweverTheCancelArrives) {
  using namespace std::chrono_literals;
  const auto start = std::chrono::system_clock::time_point{} + 1000s;
  const auto no_deadline = std::chrono::system_clock::time_point::max();
  // Past the deadline: a deadline, however late it is noticed.
  EXPECT_EQ(ClassifyCallEnd(start + 1s, start, start + 1s), StopReason::kDeadlineExceeded);
  EXPECT_EQ(ClassifyCallEnd(start + 1s, start, start + 30s), StopReason::kDeadlineExceeded);
  // The client's cancel at its own deadline outran the request's latency: still a deadline.
  EXPECT_EQ(ClassifyCallEnd(start + 10s, start, start + 10s - 200ms),
            StopReason::kDeadlineExceeded);
  EXPECT_EQ(ClassifyCallEnd(start + 1s, start, start + 1s - 200ms), StopReason::kDeadlineExceeded)
      << "a quarter of a 1 s timeout is inside the window";
  // A cancel on purpose, well before the deadline, or in a call without one.
  EXPECT_EQ(ClassifyCallEnd(start + 10s, start, start + 9s), StopReason::kClientCancelled);
  EXPECT_EQ(ClassifyCallEnd(start + 1s, start, start + 500ms), StopReason::kClientCancelled)
      << "the window never exceeds a quarter of the timeout";
  EXPECT_EQ(ClassifyCallEnd(no_deadline, start, start + 1s), StopReason::kClientCancelled);
}

TEST(RobotOwner, StartReturnsTheOperationAsAcceptedWhateverTheControlThreadDoesNext) {
  auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  OperationStore store({});
  TelemetryHub hub;
  RobotOwner owner(std::make_unique<SimRobotBackend>(model, plant::NamedIntegrator("default")), hub,
                   store, RobotOwnerOptions{});
  auto job = std::make_shared<SequenceJob>();
  job->operation = store.NewName("drop");
  job->kind = control::FindSequenceKind("drop");
  auto spec = std::make_unique<control::DropSpec>();
  spec->duration_s = 0.01;
  job->spec = std::move(spec);
  job->stream = std::make_shared<SequenceStream>(16);
  auto started = owner.Start(job);
  ASSERT_TRUE(std::holds_alternative<google::longrunning::Operation>(started));
  // The control thread runs the 10 ms drop to its end before the caller looks.
  ASSERT_TRUE(owner.WaitIdle(std::chrono::system_clock::now() + std::chrono::seconds(30)));
  const auto& accepted = std::get<google::longrunning::Operation>(started);
  EXPECT_EQ(accepted.name(), job->operation);
  EXPECT_FALSE(accepted.done()) << "the first message of the stream must show it running";
  const auto stored = store.Get(job->operation);
  ASSERT_TRUE(stored);
  EXPECT_TRUE(stored->done());
}

TEST(SequenceKinds, EveryRegisteredKindMatchesItsProtoMessagesField_by_field) {
  EXPECT_TRUE(CheckKindsAgainstProto().empty())
      << ::testing::PrintToString(CheckKindsAgainstProto());
  // Every kind's spec survives the trip through its message: what the Operation records is
  // what runs.
  for (const control::SequenceKind& kind : control::SequenceKinds()) {
    SCOPED_TRACE(kind.name);
    auto spec = kind.make_spec();
    double value = 0.125;
    for (const control::SpecField& field : spec->Fields()) {
      if (auto* d = std::get_if<double*>(&field.value)) **d = (value += 1.0);
      if (auto* t = std::get_if<std::string*>(&field.value)) **t = field.name;
      if (auto* c = std::get_if<control::SpecChoice>(&field.value)) *c->value = c->allowed.back();
      if (auto* list = std::get_if<control::SpecList>(&field.value)) {
        // Two elements, their doubles changed too: lists survive the trip element by element.
        list->resize(2);
        for (std::size_t e = 0; e < 2; ++e) {
          for (const control::SpecField& inner : list->element(e)) {
            if (auto* d = std::get_if<double*>(&inner.value)) **d = (value += 1.0);
            if (auto* n = std::get_if<int*>(&inner.value)) **n = static_cast<int>(e) + 7;
          }
        }
      }
    }
    v1::SequenceSpec proto;
    SpecToProto(kind, *spec, &proto);
    ParsedSpec parsed;
    ASSERT_FALSE(SpecFromProto(proto, &parsed));
    EXPECT_EQ(parsed.kind, &kind);
    auto want = spec->Fields();
    auto got = parsed.spec->Fields();
    ASSERT_EQ(want.size(), got.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(got[i].value.index(), want[i].value.index()) << want[i].name;
      if (auto* d = std::get_if<double*>(&want[i].value)) {
        EXPECT_EQ(*std::get<double*>(got[i].value), **d) << want[i].name;
      } else if (auto* b = std::get_if<bool*>(&want[i].value)) {
        EXPECT_EQ(*std::get<bool*>(got[i].value), **b) << want[i].name;
      } else if (auto* n = std::get_if<int*>(&want[i].value)) {
        EXPECT_EQ(*std::get<int*>(got[i].value), **n) << want[i].name;
      } else if (auto* t = std::get_if<std::string*>(&want[i].value)) {
        EXPECT_EQ(*std::get<std::string*>(got[i].value), **t) << want[i].name;
      } else if (auto* c = std::get_if<control::SpecChoice>(&want[i].value)) {
        EXPECT_EQ(*std::get<control::SpecChoice>(got[i].value).value, *c->value) << want[i].name;
      } else {
        EXPECT_EQ(std::get<control::SpecList>(got[i].value).size(),
                  std::get<control::SpecList>(want[i].value).size())
            << want[i].name;
      }
    }
  }
}

TEST(SequenceKinds, UnsetFieldsKeepTheKindsDefaults) {
  v1::SequenceSpec proto;
  proto.mutable_drop()->set_duration_s(0.5);
  ParsedSpec parsed;
  ASSERT_FALSE(SpecFromProto(proto, &parsed));
  const auto& drop = dynamic_cast<const control::DropSpec&>(*parsed.spec);
  EXPECT_EQ(drop.duration_s, 0.5);
  EXPECT_EQ(drop.torso_height_m, control::DropSpec{}.torso_height_m);
  EXPECT_EQ(drop.thigh_deg, control::DropSpec{}.thigh_deg);
  const auto error = SpecFromProto(v1::SequenceSpec{}, &parsed);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->metadata.at("field"), "spec");
  EXPECT_NE(error->message.find("drop, scripted_hop, hop"), std::string::npos) << error->message;
}

}  // namespace
}  // namespace kurmet::server
