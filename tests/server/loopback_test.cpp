// What only a real kurmetd process can show: server reflection over TCP (its client stubs
// may not share a binary with the reflection server), SIGTERM in the middle of a sequence,
// and the command-line start-up errors.
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "tests/release_only.hpp"

#include <csignal>
#include <set>

#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "tests/server/client_support.hpp"
#include "tests/server/job_support.hpp"
#include "tests/server/kurmetd_process.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

namespace reflection = grpc::reflection::v1alpha;

TEST(Loopback, ReflectionListsEveryService) {
  KurmetdProcess kurmetd({"--data-dir", MakeTemporaryDirectory("reflection").string()});
  auto channel = grpc::CreateChannel(kurmetd.address(), grpc::InsecureChannelCredentials());
  auto stub = reflection::ServerReflection::NewStub(channel);
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  auto stream = stub->ServerReflectionInfo(&context);

  reflection::ServerReflectionRequest list;
  list.set_list_services("");
  ASSERT_TRUE(stream->Write(list));
  reflection::ServerReflectionResponse response;
  ASSERT_TRUE(stream->Read(&response));
  std::set<std::string> services;
  for (const auto& s : response.list_services_response().service()) services.insert(s.name());
  for (const char* want :
       {"kurmet.v1.RobotService", "kurmet.v1.TunerService", "google.longrunning.Operations",
        "grpc.health.v1.Health", "grpc.reflection.v1alpha.ServerReflection"}) {
    EXPECT_TRUE(services.count(want)) << want << " not listed";
  }

  // The descriptors are there too: a generic client can build requests from them.
  reflection::ServerReflectionRequest symbol;
  symbol.set_file_containing_symbol("kurmet.v1.RobotService");
  ASSERT_TRUE(stream->Write(symbol));
  ASSERT_TRUE(stream->Read(&response));
  ASSERT_GE(response.file_descriptor_response().file_descriptor_proto_size(), 1);
  google::protobuf::FileDescriptorProto file;
  ASSERT_TRUE(file.ParseFromString(response.file_descriptor_response().file_descriptor_proto(0)));
  EXPECT_EQ(file.name(), "kurmet/v1/robot_service.proto");
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0);
}

TEST(Loopback, SigtermMidDropStopsTheRobotFinishesStreamsAndExitsZero) {
  const auto data_dir = MakeTemporaryDirectory("sigterm");
  std::string name;
  {
    KurmetdProcess kurmetd({"--data-dir", data_dir.string(), "--realtime"});
    auto channel = grpc::CreateChannel(kurmetd.address(), grpc::InsecureChannelCredentials());
    auto robot = v1::RobotService::NewStub(channel);
    TelemetryRecorder telemetry(*robot, 1000);
    SequenceCall call;
    std::thread runner([&] { call = CallSequence(*robot, DropRequest(5.0)); });
    ASSERT_TRUE(WaitUntilRunning(*robot, 0.3));

    const int code = kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30));
    EXPECT_EQ(code, 0) << "kurmetd must exit 0 on SIGTERM, not crash; log:\n" << kurmetd.log();
    runner.join();
    name = call.operation;
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::CANCELLED) << call.status.error_message();
    EXPECT_EQ(ErrorInfoOf(call.status).reason, "SERVER_SHUTTING_DOWN");
    // The telemetry stream was finished by the server, OK, with the hold in it.
    ASSERT_TRUE(telemetry.WaitEnded(std::chrono::seconds(10)));
    EXPECT_TRUE(telemetry.Stop().ok());
    const auto samples = telemetry.samples();
    ASSERT_FALSE(samples.empty());
    EXPECT_TRUE(samples.back().motors_holding());
    const std::string log = kurmetd.log();
    EXPECT_NE(log.find("shut down"), std::string::npos) << log;
    EXPECT_NE(log.find("rpc RunSequence"), std::string::npos) << "one log line per request:\n"
                                                              << log;
    EXPECT_NE(log.find("sequence " + name), std::string::npos) << log;
  }
  // The record of the interrupted drop was kept: a new server reports it.
  KurmetdProcess kurmetd({"--data-dir", data_dir.string()});
  auto channel = grpc::CreateChannel(kurmetd.address(), grpc::InsecureChannelCredentials());
  auto operations = google::longrunning::Operations::NewStub(channel);
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  google::longrunning::GetOperationRequest request;
  request.set_name(name);
  google::longrunning::Operation operation;
  ASSERT_TRUE(operations->GetOperation(&context, request, &operation).ok());
  EXPECT_TRUE(operation.done());
  EXPECT_EQ(operation.error().code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(ErrorInfoOf(operation.error()).reason, "SERVER_SHUTTING_DOWN");
  EXPECT_EQ(kurmetd.SignalAndWait(SIGINT, std::chrono::seconds(30)), 0) << "SIGINT as SIGTERM";
}

// kurmetd's own exit code for bad options: 2, with the reason on stderr.
int RunKurmetd(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<std::string> strings{KURMET_KURMETD_PATH};
    strings.insert(strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : strings) argv.push_back(s.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    freopen("/dev/null", "w", stdout);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A tuner job killed with kurmetd (kill -9) resumes when kurmetd starts again on the same
// data directory and ends exactly as the same job run without a kill: the same best, to the
// bit, with every evaluation recorded once and those recorded before the kill not run again.
// The job is a population search on 2 threads (its batches finish out of order); the
// uninterrupted one runs on 1, so the check is also that the worker count changes nothing.
TEST(Loopback, ATunerJobResumesAfterKill9AndEndsAsTheUninterruptedJob) {
  KURMET_RELEASE_ONLY("tuner.JobManager's resume test");
  constexpr int kBudget = 64;  // a first population of 8 and 7 generations
  const auto data_dir = MakeTemporaryDirectory("kill9").string();
  v1::SubmitJobRequest request = JumpJobRequest(kBudget, "gaco", 7);
  request.mutable_spec()->set_workers(2);
  request.mutable_spec()->set_population(8);
  std::string name;
  int done_before_kill = 0;
  {
    KurmetdProcess kurmetd({"--data-dir", data_dir});
    auto tuner = v1::TunerService::NewStub(
        grpc::CreateChannel(kurmetd.address(), grpc::InsecureChannelCredentials()));
    google::longrunning::Operation op;
    ASSERT_TRUE(SubmitJob(*tuner, request, op).ok());
    name = op.name();
    op = PollJob(*tuner, name,
                 [](const v1::TuningMetadata& m) { return m.evaluations_done() >= 16; });
    ASSERT_FALSE(op.done()) << "the job ended before the kill";
    done_before_kill = MetadataOf(op).evaluations_done();
    EXPECT_EQ(kurmetd.SignalAndWait(SIGKILL, std::chrono::seconds(10)), -SIGKILL);
  }
  KurmetdProcess kurmetd({"--data-dir", data_dir});
  auto tuner = v1::TunerService::NewStub(
      grpc::CreateChannel(kurmetd.address(), grpc::InsecureChannelCredentials()));
  const google::longrunning::Operation resumed = WaitJobDone(*tuner, name);
  ASSERT_TRUE(resumed.done());
  const v1::TuningMetadata m = MetadataOf(resumed);
  ASSERT_EQ(m.state(), v1::JOB_STATE_SUCCEEDED) << resumed.error().message();
  EXPECT_EQ(m.resumes(), 1);
  EXPECT_GE(m.evaluations_replayed(), done_before_kill);  // none of those ran again
  EXPECT_EQ(m.evaluations_done(), kBudget);

  google::longrunning::Operation op;
  request.mutable_spec()->set_workers(1);
  ASSERT_TRUE(SubmitJob(*tuner, request, op).ok());
  const google::longrunning::Operation whole = WaitJobDone(*tuner, op.name());
  ASSERT_EQ(MetadataOf(whole).state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(MetadataOf(whole).resumes(), 0);
  const v1::TuningResult a = ResultOf(resumed), b = ResultOf(whole);
  EXPECT_EQ(a.best_index(), b.best_index());
  EXPECT_EQ(a.best_objective(), b.best_objective());
  ASSERT_EQ(a.best_params_size(), b.best_params_size());
  for (int i = 0; i < a.best_params_size(); ++i) {
    EXPECT_EQ(a.best_params(i).value(), b.best_params(i).value()) << a.best_params(i).name();
  }
  grpc::ClientContext context;
  SetDeadline(context, kCallDeadline);
  v1::ListEvaluationsRequest list;
  list.set_name(name);
  v1::ListEvaluationsResponse table;
  ASSERT_TRUE(tuner->ListEvaluations(&context, list, &table).ok());
  ASSERT_EQ(table.evaluations_size(), kBudget);
  for (int i = 0; i < kBudget; ++i) EXPECT_EQ(table.evaluations(i).index(), i + 1);
  EXPECT_EQ(kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0);
}

TEST(Loopback, BadServerOptionsExitTwo) {
  const std::string dir = MakeTemporaryDirectory("bad-options").string();
  EXPECT_EQ(RunKurmetd({"--robot", "galil", "--listen", "127.0.0.1:0", "--data-dir", dir}), 2);
  EXPECT_EQ(RunKurmetd({"--robot", "nonsense", "--listen", "127.0.0.1:0", "--data-dir", dir}), 2);
  EXPECT_EQ(
      RunKurmetd({"--plant-set", "foot.radius_m=-1", "--listen", "127.0.0.1:0", "--data-dir", dir}),
      2);
  EXPECT_EQ(RunKurmetd({"--listen", "not-an-address", "--data-dir", dir}), 2);
  EXPECT_EQ(RunKurmetd({"--no-such-option"}), 2);
}

}  // namespace
}  // namespace kurmet::testing
