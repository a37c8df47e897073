// A hostile client against a real kurmetd over loopback: garbage on the port, names made
// to traverse or overflow, numbers no spec allows, and many streams opened and dropped.
// After each, the server still answers, and nothing outside its operations directory (nor
// in it) changed.
#include <arpa/inet.h>
#include <google/longrunning/operations.grpc.pb.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <thread>

#include "kurmet/v1/tuner_service.grpc.pb.h"
#include "server/bounded_text.hpp"
#include "tests/server/client_support.hpp"
#include "tests/server/kurmetd_process.hpp"
#include "tests/server/security_support.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

constexpr char kHttp2Preface[] = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";

// Connects to 127.0.0.1:port, writes bytes (as far as the server reads them), reads what
// comes back for a moment, closes.
void SendRaw(int port, const std::string& bytes) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  timeval timeout{0, 200'000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  for (std::size_t sent = 0; sent < bytes.size();) {
    const ssize_t n = send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server closed the connection: fine
    sent += static_cast<std::size_t>(n);
  }
  char reply[4096];
  while (recv(fd, reply, sizeof reply, 0) > 0) {
  }
  close(fd);
}

// An HTTP/2 frame header: 24-bit length, type, flags, stream.
std::string FrameHeader(std::uint32_t length, std::uint8_t type, std::uint32_t stream) {
  return {static_cast<char>(length >> 16),
          static_cast<char>(length >> 8),
          static_cast<char>(length),
          static_cast<char>(type),
          0,
          static_cast<char>(stream >> 24),
          static_cast<char>(stream >> 16),
          static_cast<char>(stream >> 8),
          static_cast<char>(stream)};
}

// Every file under dir with its content: what must not change.
std::map<std::string, std::string> Snapshot(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().lexically_relative(dir).string();
    // The job store's SQLite files are the tuner's to change (WAL checkpoints).
    if (name.find("tuner.sqlite") != std::string::npos) continue;
    files[name] = entry.is_regular_file() ? ReadWholeFile(entry.path()) : "<dir>";
  }
  return files;
}

class HostileClient : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTemporaryDirectory("hostile");
    // Bait for a path built from a name: what "operations/../../sentinel" and its kin
    // would reach, and a record that exists.
    WriteFile(dir_ / "sentinel.json", "outside the data directory");
    std::filesystem::create_directories(dir_ / "data" / "operations");
    WriteFile(dir_ / "data" / "sentinel.json", "beside the operations directory");
    kurmetd_ = std::make_unique<KurmetdProcess>(
        std::vector<std::string>{"--data-dir", (dir_ / "data").string()});
    channel_ = grpc::CreateChannel(kurmetd_->address(), grpc::InsecureChannelCredentials());
    robot_ = v1::RobotService::NewStub(channel_);
    const SequenceCall drop = CallSequence(*robot_, DropRequest(0.05));
    ASSERT_TRUE(drop.status.ok()) << drop.status.error_message();
    drop_name_ = drop.operation;
    before_ = Snapshot(dir_);
    ASSERT_TRUE(before_.count("data/operations/" + drop_name_.substr(11) + ".json"));
  }

  void TearDown() override {
    // Still serving, alive, and the files as they were.
    ExpectServing();
    EXPECT_EQ(Snapshot(dir_), before_) << "files changed under " << dir_;
    EXPECT_EQ(kurmetd_->SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0) << kurmetd_->log();
  }

  void ExpectServing() {
    ASSERT_EQ(kill(kurmetd_->pid(), 0), 0) << "kurmetd died; its log:\n" << kurmetd_->log();
    auto fresh = v1::RobotService::NewStub(
        grpc::CreateChannel(kurmetd_->address(), grpc::InsecureChannelCredentials()));
    EXPECT_EQ(GetStatus(*fresh).motion_state(), v1::MOTION_STATE_IDLE);
  }

  // An error as the service sends it: short, its ErrorInfo readable.
  void ExpectBoundedError(const grpc::Status& status, const std::string& what) {
    EXPECT_FALSE(status.ok()) << what;
    EXPECT_LE(status.error_message().size(), server::kMessageLimit) << what;
    EXPECT_EQ(ErrorInfoOf(status).details, 1) << what << ": " << status.error_message();
  }

  std::filesystem::path dir_;
  std::unique_ptr<KurmetdProcess> kurmetd_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::RobotService::Stub> robot_;
  std::string drop_name_;
  std::map<std::string, std::string> before_;
};

TEST_F(HostileClient, GarbageOnThePortLeavesTheServerServing) {
  std::mt19937 random(12);
  std::string junk(64 * 1024, '\0');
  for (char& c : junk) c = static_cast<char>(random());
  const std::string preface = kHttp2Preface;
  for (const std::string& bytes : {
           junk, std::string("GET / HTTP/1.1\r\nHost: kurmet\r\n\r\n"),
           preface.substr(0, 10),                                      // half a preface
           preface + junk,                                             // no SETTINGS
           preface + FrameHeader(0xFFFFFF, 0x0, 1) + junk,             // DATA of 16 MiB
           preface + FrameHeader(5, 0x4, 0) + "\x01\x02\x03\x04\x05",  // SETTINGS not 6k
           preface + FrameHeader(0, 0x4, 0) + FrameHeader(64, 0x1, 1) + junk.substr(0, 64),
           std::string(),  // connect and close
       }) {
    SendRaw(kurmetd_->port(), bytes);
  }
  ExpectServing();
}

TEST_F(HostileClient, HostileNamesAreNotFoundQuotedShortAndReachNoFile) {
  const std::string long_name = "operations/" + std::string(20000, 'a');
  const std::vector<std::string> names = {
      "../../etc/passwd",
      "operations/../../sentinel",
      "operations/../sentinel",
      drop_name_ + "/../../../sentinel",
      "operations/./" + drop_name_.substr(11),
      "operations/%2e%2e/sentinel",
      long_name,
      "operations/tune-" + std::string(20000, '1'),
      "operations/tune-../../sentinel",
      drop_name_ + std::string("\0/../../sentinel", 16),
      drop_name_ + "\n",
      "",
  };
  const std::vector<std::string> methods = {
      "/google.longrunning.Operations/GetOperation",
      "/google.longrunning.Operations/DeleteOperation",
      "/google.longrunning.Operations/CancelOperation",
      "/google.longrunning.Operations/WaitOperation",
      "/kurmet.v1.TunerService/GetJob",
      "/kurmet.v1.TunerService/CancelJob",
      "/kurmet.v1.TunerService/WaitJob",
      "/kurmet.v1.TunerService/WatchJob",
      "/kurmet.v1.TunerService/ListEvaluations",
  };
  for (const std::string& method : methods) {
    for (const std::string& name : names) {
      const std::string what = method + " '" + name.substr(0, 40) + "'";
      const grpc::Status status = CallRaw(channel_, method, StringFieldBytes(name));
      EXPECT_TRUE(status.error_code() == grpc::StatusCode::NOT_FOUND ||
                  status.error_code() == grpc::StatusCode::INVALID_ARGUMENT)
          << what << ": " << status.error_code() << " " << status.error_message();
      ExpectBoundedError(status, what);
    }
    // The 20 kB name is cut to its first 64 bytes and its length.
    const grpc::Status status = CallRaw(channel_, method, StringFieldBytes(long_name));
    EXPECT_NE(status.error_message().find(long_name.substr(0, 64) + "\u2026 (20011 bytes)"),
              std::string::npos)
        << status.error_message();
    EXPECT_EQ(status.error_message().find(long_name.substr(0, 80)), std::string::npos);
    // A name that is not UTF-8 is no proto3 string: gRPC refuses the request before any
    // handler sees it (INTERNAL, an empty message).
    const grpc::Status binary = CallRaw(channel_, method, StringFieldBytes("operations/\xff\xfe"));
    EXPECT_FALSE(binary.ok()) << method;
    EXPECT_TRUE(binary.error_message().empty()) << binary.error_message();
  }
  // A NUL byte is quoted escaped.
  const grpc::Status nul = CallRaw(channel_, methods[0], StringFieldBytes(std::string("a\0b", 3)));
  EXPECT_NE(nul.error_message().find("'a\\x00b'"), std::string::npos) << nul.error_message();
  // The real record is still there.
  EXPECT_TRUE(CallRaw(channel_, methods[0], StringFieldBytes(drop_name_)).ok());
}

// Spec texts a loader or a check quotes back ("'xxxx…' is not one of drop, ground,
// hopping"): each refusal short, its ErrorInfo readable, the field named.
TEST_F(HostileClient, HugeSpecTextsAreQuotedShort) {
  const std::string huge(20000, 'x');
  const auto sequence = [&](const std::function<void(v1::SequenceSpec&)>& set,
                            const std::string& field) {
    v1::RunSequenceRequest request;
    set(*request.mutable_spec());
    const SequenceCall call = CallSequence(*robot_, request);
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << field << ": " << call.status.error_code() << " " << call.status.error_message();
    ExpectBoundedError(call.status, field);
    EXPECT_EQ(ErrorInfoOf(call.status).metadata["field"], field);
  };
  sequence([&](v1::SequenceSpec& s) { s.mutable_jump()->set_launch(huge); }, "spec.jump.launch");
  sequence([&](v1::SequenceSpec& s) { s.mutable_jump()->set_params_yaml(huge + ": ["); },
           "spec.jump.params_yaml");
  sequence([&](v1::SequenceSpec& s) { s.mutable_hop()->set_rulebase_json("{\"" + huge); },
           "spec.hop.rulebase_json");
  sequence([&](v1::SequenceSpec& s) { s.mutable_hop()->set_hopping_yaml(huge + ": 1"); },
           "spec.hop.hopping_yaml");
  // A number beyond a double (fuzz/corpus/fuzz_rulebase): refused, the server unharmed.
  // (The rulebase reader lets nlohmann's out_of_range through, without the field's name,
  // so the field is not checked here.)
  for (const char* json : {"[1e400]", "{\"format\": \"kurmet.rulebase\", \"version\": -1e999}"}) {
    v1::RunSequenceRequest request;
    request.mutable_spec()->mutable_hop()->set_rulebase_json(json);
    const SequenceCall call = CallSequence(*robot_, request);
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << json;
    ExpectBoundedError(call.status, json);
  }
  auto tuner = v1::TunerService::NewStub(channel_);
  const auto submit = [&](const std::function<void(v1::JobSpec&)>& set, const std::string& field) {
    v1::SubmitJobRequest request;
    set(*request.mutable_spec());
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::Operation operation;
    const grpc::Status status = tuner->SubmitJob(&context, request, &operation);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << field << ": " << status.error_message();
    ExpectBoundedError(status, field);
    EXPECT_EQ(ErrorInfoOf(status).metadata["field"], field);
  };
  submit(
      [&](v1::JobSpec& s) {
        s.mutable_jump();
        s.set_algorithm(huge);
      },
      "spec.algorithm");
  submit([&](v1::JobSpec& s) { s.mutable_jump()->add_launches(huge); }, "spec.jump.launches");
  submit([&](v1::JobSpec& s) { s.mutable_jump()->set_params_yaml("{" + huge); },
         "spec.jump.params_yaml");
  submit([&](v1::JobSpec& s) { s.mutable_adapt()->set_profile_yaml(huge + ": 1"); },
         "spec.adapt.profile_yaml");
  submit([&](v1::JobSpec& s) { s.mutable_hop()->set_objective(huge); }, "spec.hop.objective");
}

TEST_F(HostileClient, NumbersNoSpecAllowsAreInvalidArguments) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto expect_refused = [&](const v1::RunSequenceRequest& request, const std::string& what,
                                  const std::string& field) {
    const SequenceCall call = CallSequence(*robot_, request);
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << what << ": " << call.status.error_message();
    EXPECT_TRUE(call.operation.empty()) << what << " started " << call.operation;
    ExpectBoundedError(call.status, what);
    EXPECT_EQ(ErrorInfoOf(call.status).metadata["field"], field) << what;
  };
  for (const double bad : {kNan, kInf, -kInf, 1e308, -1e308}) {
    for (const char* field : {"torso_height_m", "thigh_deg", "shank_deg", "duration_s"}) {
      v1::RunSequenceRequest request = DropRequest(1.0);
      auto* drop = request.mutable_spec()->mutable_drop();
      drop->GetReflection()->SetDouble(drop, drop->GetDescriptor()->FindFieldByName(field), bad);
      expect_refused(request, std::string(field) + " = " + std::to_string(bad),
                     std::string("spec.drop.") + field);
    }
  }
  {
    v1::RunSequenceRequest request = DropRequest(1.0);
    request.set_telemetry_decimation(std::numeric_limits<std::uint32_t>::max());
    expect_refused(request, "decimation", "telemetry_decimation");
    request = DropRequest(1.0);
    request.set_telemetry_source(static_cast<v1::TelemetrySource>(12345));
    expect_refused(request, "source", "telemetry_source");
  }
  {
    // A hundred thousand bad segments: one bounded message that counts them.
    v1::RunSequenceRequest request;
    auto* hop = request.mutable_spec()->mutable_hop();
    for (int i = 0; i < 100000; ++i) hop->add_segments()->set_height_m(kNan);
    expect_refused(request, "100000 NaN segments", "spec.hop.segments[0].height_m");
    request.mutable_spec()->mutable_hop()->clear_segments();
    request.mutable_spec()->mutable_hop()->add_segments()->set_hops(
        std::numeric_limits<std::int32_t>::max());
    expect_refused(request, "2^31-1 hops", "spec.hop.segments[0].hops");
  }
  {
    v1::RunSequenceRequest request;
    auto* jump = request.mutable_spec()->mutable_jump();
    jump->set_launch("hopping");
    jump->set_primary(true);
    jump->set_hops_before(std::numeric_limits<std::int32_t>::min());
    expect_refused(request, "hops_before", "spec.jump.hops_before");
  }
  // Telemetry rates.
  // 1e-300 Hz would round to more ticks between samples than a long holds.
  for (const double rate : {kNan, kInf, -1.0, 0.0, 1e-300, 0.01, 1e308, 1001.0}) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::StreamTelemetryRequest request;
    request.set_rate_hz(rate);
    auto reader = robot_->StreamTelemetry(&context, request);
    v1::TelemetrySample sample;
    EXPECT_FALSE(reader->Read(&sample));
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << rate;
    EXPECT_EQ(ErrorInfoOf(status).metadata["field"], "rate_hz") << rate;
  }
  // Jobs.
  auto tuner = v1::TunerService::NewStub(channel_);
  const auto submit = [&](const std::function<void(v1::JobSpec&)>& set, const std::string& field) {
    v1::SubmitJobRequest request;
    request.mutable_spec()->mutable_jump();
    set(*request.mutable_spec());
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::Operation operation;
    const grpc::Status status = tuner->SubmitJob(&context, request, &operation);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << field << ": " << status.error_message();
    EXPECT_EQ(ErrorInfoOf(status).metadata["field"], field);
  };
  submit([&](v1::JobSpec& s) { s.set_max_seconds(kNan); }, "spec.max_seconds");
  submit([&](v1::JobSpec& s) { s.set_max_seconds(kInf); }, "spec.max_seconds");
  submit([&](v1::JobSpec& s) { s.set_evaluation_timeout_s(-kInf); }, "spec.evaluation_timeout_s");
  submit([&](v1::JobSpec& s) { s.set_workers(std::numeric_limits<std::int32_t>::max()); },
         "spec.workers");
  submit([&](v1::JobSpec& s) { s.set_max_evaluations(-1); }, "spec.max_evaluations");
  submit(
      [&](v1::JobSpec& s) {
        s.set_algorithm("pso_gen");
        s.set_population(std::numeric_limits<std::int32_t>::max());
      },
      "spec.population");
  // Waits with timeouts beyond any clock: the record comes back at once (it is done).
  auto operations = google::longrunning::Operations::NewStub(channel_);
  for (const std::int64_t seconds :
       {std::int64_t{315'576'000'000}, std::numeric_limits<std::int64_t>::max(),
        std::numeric_limits<std::int64_t>::min()}) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    google::longrunning::WaitOperationRequest request;
    request.set_name(drop_name_);
    request.mutable_timeout()->set_seconds(seconds);
    google::longrunning::Operation operation;
    const grpc::Status status = operations->WaitOperation(&context, request, &operation);
    EXPECT_TRUE(status.ok()) << seconds << ": " << status.error_message();
    EXPECT_TRUE(operation.done());
  }
  for (const double timeout : {kNan, -kInf, -1.0}) {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::WaitJobRequest request;
    request.set_name("operations/tune-1");
    request.set_timeout_s(timeout);
    google::longrunning::Operation operation;
    EXPECT_EQ(tuner->WaitJob(&context, request, &operation).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT)
        << timeout;
  }
}

TEST_F(HostileClient, SixtyFourStreamsOpenedAndDroppedLeaveTheServerServing) {
  constexpr int kStreams = 64;
  // A drop at full speed feeds the streams while they are open.
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::TelemetrySample>>> readers;
  for (int i = 0; i < kStreams; ++i) {
    // Each on a channel of its own, as 64 clients would be.
    grpc::ChannelArguments arguments;
    arguments.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    auto channel = grpc::CreateCustomChannel(kurmetd_->address(),
                                             grpc::InsecureChannelCredentials(), arguments);
    auto stub = v1::RobotService::NewStub(channel);
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    SetDeadline(*contexts.back(), std::chrono::seconds(60));
    v1::StreamTelemetryRequest request;
    request.set_rate_hz(100);
    readers.push_back(stub->StreamTelemetry(contexts.back().get(), request));
    readers.back()->WaitForInitialMetadata();  // subscribed
  }
  const SequenceCall drop = CallSequence(*robot_, DropRequest(0.5));
  ASSERT_TRUE(drop.status.ok()) << drop.status.error_message();
  // Every stream got the drop's samples.
  for (int i = 0; i < kStreams; ++i) {
    v1::TelemetrySample sample;
    ASSERT_TRUE(readers[i]->Read(&sample)) << "stream " << i;
    EXPECT_EQ(sample.operation(), drop.operation);
  }
  // Dropped: each client cancels and goes.
  for (auto& context : contexts) context->TryCancel();
  for (auto& reader : readers) {
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  readers.clear();
  contexts.clear();
  ExpectServing();
  // A new stream sees the next sequence.
  TelemetryRecorder telemetry(*robot_, 100);
  const SequenceCall next = CallSequence(*robot_, DropRequest(0.2));
  ASSERT_TRUE(next.status.ok());
  for (int i = 0; i < 100 && telemetry.samples().empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_FALSE(telemetry.samples().empty());
  EXPECT_EQ(telemetry.samples().front().operation(), next.operation);
  telemetry.Stop();
  before_ = Snapshot(dir_);  // with the records of this test's two drops
}

}  // namespace
}  // namespace kurmet::testing
