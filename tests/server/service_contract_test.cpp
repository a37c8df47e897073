// The kurmet.v1 contract, tested against a server: compiled into the loopback binary (a
// real kurmetd over TCP on a free port) and into the in-process binary (the same services
// behind an in-process channel). README "API" lists what is pinned here.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "grpc/health/v1/health.grpc.pb.h"
#include "plant/integrator.hpp"
#include "tests/server/client_support.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

using google::longrunning::Operations;

// A drop long enough to be interrupted: with --realtime it takes 5 s of wall time.
constexpr double kLongDrop_s = 5.0;
// How long kurmetd commands the motors to hold after a stop (its --hold-s default).
constexpr double kHold_s = 0.1;

v1::DropSpec& Drop(v1::RunSequenceRequest& request) {
  return *request.mutable_spec()->mutable_drop();
}

TargetOptions Realtime() {
  TargetOptions options;
  options.realtime = true;
  return options;
}

TargetOptions WithDataDir(const std::filesystem::path& dir) {
  TargetOptions options;
  options.data_dir = dir;
  return options;
}

class ServiceContract : public ::testing::Test {
 protected:
  void Start(TargetOptions options = {}) {
    target_ = StartTarget(options);
    robot_ = v1::RobotService::NewStub(target_->channel());
    operations_ = Operations::NewStub(target_->channel());
  }

  google::longrunning::Operation WaitOperation(const std::string& name) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::WaitOperationRequest request;
    request.set_name(name);
    request.mutable_timeout()->set_seconds(kCallDeadline.count());
    google::longrunning::Operation operation;
    const grpc::Status status = operations_->WaitOperation(&context, request, &operation);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return operation;
  }

  grpc::Status GetOperation(const std::string& name, google::longrunning::Operation* operation) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::GetOperationRequest request;
    request.set_name(name);
    return operations_->GetOperation(&context, request, operation);
  }

  int CountOperations() {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::ListOperationsResponse response;
    const grpc::Status status = operations_->ListOperations(
        &context, google::longrunning::ListOperationsRequest{}, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response.operations_size();
  }

  v1::StopResponse Stop() {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::StopResponse response;
    const grpc::Status status = robot_->Stop(&context, v1::StopRequest{}, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

  static v1::RunSequenceRequest LongDrop() { return DropRequest(kLongDrop_s); }

  // After a stop: samples of the operation flagged as holding, about hold_s of them, and the
  // motors really held (they barely move while holding).
  static void ExpectMotorsHeld(const std::vector<v1::TelemetrySample>& all,
                               const std::string& operation) {
    std::vector<v1::TelemetrySample> holding, moving;
    for (const auto& s : all) {
      if (s.operation() != operation) continue;
      (s.motors_holding() ? holding : moving).push_back(s);
    }
    ASSERT_FALSE(moving.empty()) << "no telemetry while the drop ran";
    ASSERT_GE(holding.size(), static_cast<std::size_t>(0.5 * kHold_s / 0.001))
        << "too few samples of the hold";
    EXPECT_TRUE(all.back().motors_holding()) << "the last sample must show the motors holding";
    EXPECT_LT(moving.back().t_s(), kLongDrop_s - 1.0) << "the drop was not stopped early";
    for (int m = 0; m < 4; ++m) {
      // The hold starts where the motor stood (no jump) ...
      EXPECT_NEAR(holding.front().motor_angle_rad(m), moving.back().motor_angle_rad(m), 0.05)
          << "motor " << m;
      // ... and the position loop keeps it there, to within its steady error under the
      // changing leg load: 1 rad motor side is 8 mrad at the link (observed: about 0.5).
      double lo = holding.front().motor_angle_rad(m), hi = lo;
      for (const auto& s : holding) {
        lo = std::min(lo, s.motor_angle_rad(m));
        hi = std::max(hi, s.motor_angle_rad(m));
      }
      EXPECT_LT(hi - lo, 1.0) << "motor " << m << " moved while holding";
    }
  }

  std::unique_ptr<ServerTarget> target_;
  std::unique_ptr<v1::RobotService::Stub> robot_;
  std::unique_ptr<Operations::Stub> operations_;
};

TEST_F(ServiceContract, HealthIsServingForTheServerAndEachService) {
  Start();
  auto health = grpc::health::v1::Health::NewStub(target_->channel());
  for (const std::string service :
       {"", "kurmet.v1.RobotService", "google.longrunning.Operations"}) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(service);
    grpc::health::v1::HealthCheckResponse response;
    const grpc::Status status = health->Check(&context, request, &response);
    ASSERT_TRUE(status.ok()) << service << ": " << status.error_message();
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING) << service;
  }
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service("no.such.Service");
  grpc::health::v1::HealthCheckResponse response;
  EXPECT_EQ(health->Check(&context, request, &response).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServiceContract, StatusOfAnIdleSimulatedRobot) {
  Start();
  const v1::RobotStatus status = GetStatus(*robot_);
  EXPECT_EQ(status.backend(), "sim");
  EXPECT_TRUE(status.connected());
  EXPECT_EQ(status.motion_state(), v1::MOTION_STATE_IDLE);
  EXPECT_FALSE(status.has_current_sequence());
  EXPECT_FALSE(status.has_last_fault());
  EXPECT_DOUBLE_EQ(status.control_period_s(), 0.001);
  EXPECT_EQ(status.integrator(), plant::NamedIntegrator("default").name);
}

TEST_F(ServiceContract, DropGivesTheEventsOfTheRunnerInProcess) {
  Start();
  control::DropSpec spec;
  spec.torso_height_m = 0.58;
  spec.thigh_deg = -12;
  spec.shank_deg = 12;
  spec.duration_s = 1.0;
  const ReferenceDropRun reference = ReferenceDrop(spec);
  ASSERT_EQ(reference.run.run.end, control::RunResult::End::kCompleted);
  const auto& want_events = reference.run.run.events;
  ASSERT_GE(want_events.size(), 3u) << "the reference drop must hop at least once";

  const SequenceCall call = CallSequence(*robot_, DropRequest(spec));
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();

  // Order: the operation as accepted first, the result last.
  ASSERT_GE(call.updates.size(), 2u);
  EXPECT_TRUE(call.updates.front().has_operation());
  EXPECT_FALSE(call.updates.front().operation().done());
  EXPECT_EQ(call.operation.rfind("operations/drop-", 0), 0u) << call.operation;
  EXPECT_TRUE(call.updates.back().has_result());
  ASSERT_TRUE(call.has_result);
  ASSERT_TRUE(call.result.has_drop());

  ASSERT_EQ(call.result.events_size(), static_cast<int>(want_events.size()));
  ASSERT_EQ(call.events.size(), want_events.size()) << "events streamed as they happen";
  for (std::size_t i = 0; i < want_events.size(); ++i) {
    const auto& want = want_events[i];
    const auto& got = call.result.events(static_cast<int>(i));
    EXPECT_EQ(got.kind(), static_cast<int>(want.kind) + 1) << "event " << i;
    EXPECT_DOUBLE_EQ(got.t_s(), want.t_s) << "event " << i;
    EXPECT_DOUBLE_EQ(got.torso_height_m(), want.torso_height_m) << "event " << i;
    EXPECT_EQ(call.events[i].SerializeAsString(), got.SerializeAsString()) << "event " << i;
  }
  EXPECT_DOUBLE_EQ(call.result.drop().settled_torso_height_m(), reference.settled_torso_height_m);
  EXPECT_EQ(call.result.integrator(), plant::NamedIntegrator("default").name);
  EXPECT_DOUBLE_EQ(call.result.duration_s(), spec.duration_s);

  // The operation record holds the same result.
  google::longrunning::Operation operation;
  ASSERT_TRUE(GetOperation(call.operation, &operation).ok());
  EXPECT_TRUE(operation.done());
  v1::SequenceResult stored;
  ASSERT_TRUE(operation.response().UnpackTo(&stored));
  EXPECT_EQ(stored.SerializeAsString(), call.result.SerializeAsString());
  v1::SequenceMetadata metadata;
  ASSERT_TRUE(operation.metadata().UnpackTo(&metadata));
  EXPECT_EQ(metadata.state(), v1::MOTION_STATE_IDLE);
  EXPECT_DOUBLE_EQ(metadata.request().spec().drop().torso_height_m(), 0.58);
  EXPECT_TRUE(metadata.has_end_time());
  EXPECT_EQ(GetStatus(*robot_).motion_state(), v1::MOTION_STATE_IDLE);
}

TEST_F(ServiceContract, DropWithDefaultsMatchesTheDefaultDropSpec) {
  Start();
  control::DropSpec spec;  // the kurmet-sim defaults, but a short run
  spec.duration_s = 0.3;
  const ReferenceDropRun reference = ReferenceDrop(spec);
  const SequenceCall call = CallSequence(*robot_, DropRequest(0.3));
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  const auto& want = reference.run.run.events;
  ASSERT_EQ(call.result.events_size(), static_cast<int>(want.size()));
  ASSERT_GE(want.size(), 1u) << "0.3 s from 0.60 m touches down";
  EXPECT_DOUBLE_EQ(call.result.events(0).t_s(), want[0].t_s);
  EXPECT_DOUBLE_EQ(call.result.drop().settled_torso_height_m(), reference.settled_torso_height_m);
  // The Operation records every field of the spec, defaults resolved.
  ASSERT_FALSE(call.updates.empty());
  v1::SequenceMetadata metadata;
  ASSERT_TRUE(call.updates.front().operation().metadata().UnpackTo(&metadata));
  EXPECT_DOUBLE_EQ(metadata.request().spec().drop().torso_height_m(), spec.torso_height_m);
  EXPECT_DOUBLE_EQ(metadata.request().spec().drop().thigh_deg(), spec.thigh_deg);
  EXPECT_DOUBLE_EQ(metadata.request().spec().drop().shank_deg(), spec.shank_deg);
}

TEST_F(ServiceContract, DropTelemetryIsTheGroundTruthOfThePlantLibrary) {
  Start();
  control::DropSpec spec;
  spec.duration_s = 0.3;
  std::vector<plant::PlantSample> reference_samples;
  const ReferenceDropRun reference = ReferenceDrop(spec, &reference_samples);
  ASSERT_EQ(reference_samples.size(), 301u);

  v1::RunSequenceRequest request = DropRequest(0.3);
  request.set_telemetry_decimation(10);
  const SequenceCall call = CallSequence(*robot_, request);
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  ASSERT_EQ(call.samples.size(), 31u) << "ticks 0, 10, ..., 300";
  for (std::size_t i = 0; i < call.samples.size(); ++i) {
    const v1::TelemetrySample& got = call.samples[i];
    const plant::PlantSample& want = reference_samples[10 * i];
    EXPECT_EQ(got.source(), v1::TELEMETRY_SOURCE_GROUND_TRUTH);
    EXPECT_EQ(got.operation(), call.operation);
    EXPECT_FALSE(got.motors_holding());
    EXPECT_DOUBLE_EQ(got.t_s(), want.t_s);
    EXPECT_DOUBLE_EQ(got.torso_height_m(), want.torso_height_m) << "sample " << i;
    ASSERT_EQ(got.motor_angle_rad_size(), 4);
    EXPECT_DOUBLE_EQ(got.motor_angle_rad(1), want.motor_angle_rad[1]) << "sample " << i;
    ASSERT_EQ(got.foot_force_n_size(), 6);
    EXPECT_DOUBLE_EQ(got.foot_force_n(2), want.foot_force_W_n[0].z()) << "sample " << i;
    EXPECT_DOUBLE_EQ(got.mechanical_energy_j(), want.mechanical_energy_j) << "sample " << i;
  }
  // Sampling does not change the run.
  ASSERT_EQ(call.result.events_size(), static_cast<int>(reference.run.run.events.size()));
  EXPECT_EQ(call.result.samples_dropped(), 0u);
}

TEST_F(ServiceContract, DropTelemetryFromTheSensors) {
  Start();
  v1::RunSequenceRequest request = DropRequest(0.05);
  request.set_telemetry_decimation(1);
  request.set_telemetry_source(v1::TELEMETRY_SOURCE_SENSORS);
  const SequenceCall call = CallSequence(*robot_, request);
  ASSERT_TRUE(call.status.ok()) << call.status.error_message();
  ASSERT_EQ(call.samples.size(), 51u);
  const v1::TelemetrySample& first = call.samples.front();
  EXPECT_EQ(first.source(), v1::TELEMETRY_SOURCE_SENSORS);
  // The torso height from the boom encoder (App. C), quantised: within a millimetre.
  EXPECT_NEAR(first.torso_height_m(), 0.60, 1e-3);
  EXPECT_EQ(first.motor_angle_rad_size(), 4);
  EXPECT_EQ(first.usea_torque_nm_size(), 0) << "the sensors do not measure torques";
}

TEST_F(ServiceContract, SecondMotionWhileADropRunsIsAbortedRobotBusy) {
  Start(Realtime());
  SequenceCall first;
  std::thread runner([&] { first = CallSequence(*robot_, LongDrop()); });
  ASSERT_TRUE(WaitUntilRunning(*robot_, 0.05));
  const std::string running = GetStatus(*robot_).current_sequence().operation();

  const SequenceCall busy = CallSequence(*robot_, DropRequest(0.3));
  EXPECT_EQ(busy.status.error_code(), grpc::StatusCode::ABORTED);
  ErrorInfoView info = ErrorInfoOf(busy.status);
  EXPECT_EQ(info.details, 1) << "exactly one ErrorInfo";
  EXPECT_EQ(info.reason, "ROBOT_BUSY");
  EXPECT_EQ(info.domain, "kurmet.v1");
  EXPECT_EQ(info.metadata["operation"], running);
  EXPECT_TRUE(busy.updates.empty()) << "a refused drop streams nothing";
  // The running drop goes on undisturbed.
  EXPECT_EQ(GetStatus(*robot_).current_sequence().operation(), running);

  Stop();
  runner.join();
  EXPECT_EQ(first.status.error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(ServiceContract, StopMidDropEndsItCancelledWithTheMotorsHolding) {
  Start(Realtime());
  TelemetryRecorder telemetry(*robot_, 1000);
  SequenceCall call;
  std::thread runner([&] { call = CallSequence(*robot_, LongDrop()); });
  ASSERT_TRUE(WaitUntilRunning(*robot_, 0.3));

  const v1::StopResponse stopped = Stop();
  // Stop returns once the robot reports idle.
  EXPECT_EQ(GetStatus(*robot_).motion_state(), v1::MOTION_STATE_IDLE);
  runner.join();
  EXPECT_TRUE(stopped.was_running());
  EXPECT_EQ(stopped.operation(), call.operation);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::CANCELLED) << call.status.error_message();
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "STOPPED");
  EXPECT_FALSE(call.has_result);

  const google::longrunning::Operation operation = WaitOperation(call.operation);
  EXPECT_TRUE(operation.done());
  EXPECT_EQ(operation.error().code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(ErrorInfoOf(operation.error()).reason, "STOPPED");

  // Nothing advances while idle: no more samples arrive.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::size_t count = telemetry.samples().size();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(telemetry.samples().size(), count);
  telemetry.Stop();
  ExpectMotorsHeld(telemetry.samples(), call.operation);

  // A second Stop finds nothing running.
  EXPECT_FALSE(Stop().was_running());
}

TEST_F(ServiceContract, ClientCancellingTheDropEndsItCancelledWithTheMotorsHolding) {
  Start(Realtime());
  TelemetryRecorder telemetry(*robot_, 1000);
  grpc::ClientContext context;
  SetDeadline(context, std::chrono::milliseconds(120'000));
  SequenceCall call;
  std::thread runner([&] { call = CallSequence(*robot_, LongDrop(), &context); });
  ASSERT_TRUE(WaitUntilRunning(*robot_, 0.3));
  const std::string name = GetStatus(*robot_).current_sequence().operation();
  context.TryCancel();
  runner.join();
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::CANCELLED);

  const google::longrunning::Operation operation = WaitOperation(name);
  EXPECT_TRUE(operation.done());
  EXPECT_EQ(operation.error().code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(ErrorInfoOf(operation.error()).reason, "CLIENT_CANCELLED");
  EXPECT_EQ(GetStatus(*robot_).motion_state(), v1::MOTION_STATE_IDLE);
  telemetry.Stop();
  ExpectMotorsHeld(telemetry.samples(), name);
}

TEST_F(ServiceContract, DeadlineExceededMidDropStopsTheRobot) {
  Start(Realtime());
  grpc::ClientContext context;
  SetDeadline(context, std::chrono::milliseconds(1000));
  const SequenceCall call = CallSequence(*robot_, LongDrop(), &context);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  ASSERT_FALSE(call.operation.empty()) << "the drop started before the deadline";

  const google::longrunning::Operation operation = WaitOperation(call.operation);
  EXPECT_TRUE(operation.done());
  EXPECT_EQ(operation.error().code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(ErrorInfoOf(operation.error()).reason, "DEADLINE_EXCEEDED");
  v1::SequenceMetadata metadata;
  ASSERT_TRUE(operation.metadata().UnpackTo(&metadata));
  EXPECT_LT(metadata.t_s(), kLongDrop_s - 1.0) << "the robot ran on after the deadline";
  EXPECT_EQ(GetStatus(*robot_).motion_state(), v1::MOTION_STATE_IDLE);

  // A short call whose deadline has already passed never reaches the robot.
  grpc::ClientContext expired;
  expired.set_deadline(std::chrono::system_clock::now() - std::chrono::seconds(1));
  v1::RobotStatus status;
  EXPECT_EQ(robot_->GetStatus(&expired, v1::GetStatusRequest{}, &status).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
}

struct BadDrop {
  const char* name;
  void (*set)(v1::RunSequenceRequest&);
  const char* field;
  const char* reason;
};

TEST_F(ServiceContract, EachBadDropArgumentIsInvalidArgumentNamingTheField) {
  Start();
  const BadDrop cases[] = {
      {"NaN height", [](v1::RunSequenceRequest& r) { Drop(r).set_torso_height_m(std::nan("")); },
       "spec.drop.torso_height_m", "FIELD_OUT_OF_RANGE"},
      {"height into the ground", [](v1::RunSequenceRequest& r) { Drop(r).set_torso_height_m(0.2); },
       "spec.drop.torso_height_m", "FIELD_OUT_OF_RANGE"},
      {"negative duration", [](v1::RunSequenceRequest& r) { Drop(r).set_duration_s(-1); },
       "spec.drop.duration_s", "FIELD_OUT_OF_RANGE"},
      {"infinite duration",
       [](v1::RunSequenceRequest& r) {
         Drop(r).set_duration_s(std::numeric_limits<double>::infinity());
       },
       "spec.drop.duration_s", "FIELD_OUT_OF_RANGE"},
      {"thigh beyond the hip limit", [](v1::RunSequenceRequest& r) { Drop(r).set_thigh_deg(170); },
       "spec.drop.thigh_deg", "FIELD_OUT_OF_RANGE"},
      {"shank beyond the knee limit", [](v1::RunSequenceRequest& r) { Drop(r).set_shank_deg(-80); },
       "spec.drop.shank_deg", "FIELD_OUT_OF_RANGE"},
      {"scripted hop without thrust time",
       [](v1::RunSequenceRequest& r) {
         r.mutable_spec()->mutable_scripted_hop()->set_thrust_time_s(0);
       },
       "spec.scripted_hop.thrust_time_s", "FIELD_OUT_OF_RANGE"},
      {"no sequence kind", [](v1::RunSequenceRequest& r) { r.clear_spec(); }, "spec",
       "FIELD_OUT_OF_RANGE"},
      {"unknown telemetry source enum",
       [](v1::RunSequenceRequest& r) {
         r.set_telemetry_source(static_cast<v1::TelemetrySource>(7));
       },
       "telemetry_source", "UNKNOWN_ENUM_VALUE"},
      {"decimation too large",
       [](v1::RunSequenceRequest& r) { r.set_telemetry_decimation(1'000'000); },
       "telemetry_decimation", "FIELD_OUT_OF_RANGE"},
  };
  for (const BadDrop& c : cases) {
    SCOPED_TRACE(c.name);
    v1::RunSequenceRequest request = DropRequest(1.0);
    c.set(request);
    const SequenceCall call = CallSequence(*robot_, request);
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(call.status.error_message().find(c.field), std::string::npos)
        << call.status.error_message();
    ErrorInfoView info = ErrorInfoOf(call.status);
    EXPECT_EQ(info.details, 1);
    EXPECT_EQ(info.reason, c.reason);
    EXPECT_EQ(info.metadata["field"], c.field);
    EXPECT_TRUE(call.updates.empty());
  }
  // The range is part of the message.
  v1::RunSequenceRequest request = DropRequest(1.0);
  Drop(request).set_torso_height_m(std::nan(""));
  const SequenceCall call = CallSequence(*robot_, request);
  EXPECT_NE(call.status.error_message().find("allowed range [0, "), std::string::npos)
      << call.status.error_message();
  // Refused requests leave no operation behind and the robot idle.
  EXPECT_EQ(CountOperations(), 0);
  EXPECT_EQ(GetStatus(*robot_).motion_state(), v1::MOTION_STATE_IDLE);
}

TEST_F(ServiceContract, EachBadTelemetryArgumentIsInvalidArgumentNamingTheField) {
  Start();
  struct Case {
    double rate_hz;
    int source;
    const char* field;
  };
  for (const Case c :
       {Case{0, 0, "rate_hz"}, Case{-5, 0, "rate_hz"}, Case{std::nan(""), 0, "rate_hz"},
        Case{2000, 0, "rate_hz"}, Case{10, 9, "source"}}) {
    SCOPED_TRACE(c.field);
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::StreamTelemetryRequest request;
    request.set_rate_hz(c.rate_hz);
    request.set_source(static_cast<v1::TelemetrySource>(c.source));
    auto reader = robot_->StreamTelemetry(&context, request);
    v1::TelemetrySample sample;
    EXPECT_FALSE(reader->Read(&sample));
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(ErrorInfoOf(status).metadata["field"], c.field);
    EXPECT_NE(status.error_message().find(c.field), std::string::npos);
  }
}

TEST_F(ServiceContract, TelemetryStreamsAtTheRequestedRateOnlyWhileSomethingRuns) {
  Start();
  TelemetryRecorder telemetry(*robot_, 100);  // every 10th tick
  const SequenceCall call = CallSequence(*robot_, DropRequest(0.3));
  ASSERT_TRUE(call.status.ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  telemetry.Stop();
  const auto samples = telemetry.samples();
  // 0.3 s of drop at 100 Hz: 30 or 31 samples (the tick counter spans sequences).
  ASSERT_GE(samples.size(), 30u);
  ASSERT_LE(samples.size(), 31u);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_NEAR(samples[i].t_s() - samples[i - 1].t_s(), 0.01, 1e-9);
    EXPECT_EQ(samples[i].operation(), call.operation);
  }
}

TEST_F(ServiceContract, OperationsServiceGetListWaitCancelDelete) {
  Start(Realtime());
  const SequenceCall done = CallSequence(*robot_, DropRequest(0.05));
  ASSERT_TRUE(done.status.ok());

  // Cancel a running one: it ends like a Stop.
  SequenceCall running;
  std::thread runner([&] { running = CallSequence(*robot_, LongDrop()); });
  ASSERT_TRUE(WaitUntilRunning(*robot_, 0.1));
  const std::string name = GetStatus(*robot_).current_sequence().operation();
  {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::CancelOperationRequest request;
    request.set_name(name);
    google::protobuf::Empty empty;
    EXPECT_TRUE(operations_->CancelOperation(&context, request, &empty).ok());
  }
  runner.join();
  EXPECT_EQ(running.status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(WaitOperation(name).error().code(), grpc::StatusCode::CANCELLED);

  EXPECT_EQ(CountOperations(), 2);
  google::longrunning::Operation operation;
  const grpc::Status missing = GetOperation("operations/drop-999", &operation);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ErrorInfoOf(missing).reason, "OPERATION_NOT_FOUND");
  {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::DeleteOperationRequest request;
    request.set_name(done.operation);
    google::protobuf::Empty empty;
    EXPECT_TRUE(operations_->DeleteOperation(&context, request, &empty).ok());
  }
  EXPECT_EQ(GetOperation(done.operation, &operation).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(CountOperations(), 1);
}

TEST_F(ServiceContract, FinishedOperationsSurviveARestart) {
  const std::filesystem::path data_dir = MakeTemporaryDirectory("restart");
  std::string name;
  v1::SequenceResult result;
  {
    Start(WithDataDir(data_dir));
    const SequenceCall call = CallSequence(*robot_, DropRequest(0.3));
    ASSERT_TRUE(call.status.ok());
    name = call.operation;
    result = call.result;
    robot_.reset();
    operations_.reset();
    target_.reset();
  }
  // A record left running by a server that died mid-sequence.
  {
    std::ofstream out(data_dir / "operations" / "drop-41.json");
    out << R"({"name": "operations/drop-41", "done": false})";
  }
  Start(WithDataDir(data_dir));
  google::longrunning::Operation operation;
  ASSERT_TRUE(GetOperation(name, &operation).ok());
  EXPECT_TRUE(operation.done());
  v1::SequenceResult stored;
  ASSERT_TRUE(operation.response().UnpackTo(&stored));
  EXPECT_EQ(stored.SerializeAsString(), result.SerializeAsString());

  ASSERT_TRUE(GetOperation("operations/drop-41", &operation).ok());
  EXPECT_TRUE(operation.done()) << "nothing runs after a restart";
  EXPECT_EQ(operation.error().code(), grpc::StatusCode::ABORTED);
  EXPECT_EQ(ErrorInfoOf(operation.error()).reason, "SERVER_RESTARTED");

  // New operations get new names.
  const SequenceCall next = CallSequence(*robot_, DropRequest(0.05));
  ASSERT_TRUE(next.status.ok());
  EXPECT_EQ(next.operation, "operations/drop-42");
}

}  // namespace
}  // namespace kurmet::testing
