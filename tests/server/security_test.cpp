// kurmetd's TLS and token (server/call_auth.hpp, server/tls_credentials.hpp) against a real
// kurmetd over loopback: TLS with the test's own CA and not without it; every method of the
// robot, tuner and operations services held to its access, without, with a wrong and with
// the right token, read-only calls open or not (--auth-read-only); a stop from a second
// authenticated client while a drop runs; the start-up errors of the options.
#include <google/protobuf/descriptor.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <thread>

#include "tests/server/client_support.hpp"
#include "tests/server/kurmetd_process.hpp"
#include "tests/server/security_support.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

constexpr char kToken[] = "lab-7f3a9c2e41d8";
const std::string kBearer = std::string("Bearer ") + kToken;

// Every method of the guarded services and whether it is a motion or job call (true) or a
// read-only one. A method added to a service without a line here fails the test below.
const std::map<std::string, bool>& MotionMethods() {
  static const std::map<std::string, bool> methods = {
      {"kurmet.v1.RobotService/GetStatus", false},
      {"kurmet.v1.RobotService/RunSequence", true},
      {"kurmet.v1.RobotService/StreamTelemetry", false},
      {"kurmet.v1.RobotService/Stop", true},
      {"kurmet.v1.TunerService/SubmitJob", true},
      {"kurmet.v1.TunerService/GetJob", false},
      {"kurmet.v1.TunerService/ListJobs", false},
      {"kurmet.v1.TunerService/CancelJob", true},
      {"kurmet.v1.TunerService/WaitJob", false},
      {"kurmet.v1.TunerService/WatchJob", false},
      {"kurmet.v1.TunerService/ListEvaluations", false},
      {"google.longrunning.Operations/ListOperations", false},
      {"google.longrunning.Operations/GetOperation", false},
      {"google.longrunning.Operations/DeleteOperation", true},
      {"google.longrunning.Operations/CancelOperation", true},
      {"google.longrunning.Operations/WaitOperation", false},
  };
  return methods;
}

// "service/method" of every method the three services declare.
std::vector<std::string> DeclaredMethods() {
  std::vector<std::string> names;
  for (const char* service :
       {"kurmet.v1.RobotService", "kurmet.v1.TunerService", "google.longrunning.Operations"}) {
    const auto* descriptor =
        google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(service);
    if (!descriptor) {
      ADD_FAILURE() << service << " is not linked in";
      continue;
    }
    for (int i = 0; i < descriptor->method_count(); ++i) {
      names.push_back(std::string(service) + "/" + descriptor->method(i)->name());
    }
  }
  return names;
}

std::shared_ptr<grpc::Channel> PlainChannel(const KurmetdProcess& kurmetd) {
  return grpc::CreateChannel(kurmetd.address(), grpc::InsecureChannelCredentials());
}

std::shared_ptr<grpc::Channel> TlsChannel(const KurmetdProcess& kurmetd,
                                          const std::filesystem::path& ca) {
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = ReadWholeFile(ca);
  return grpc::CreateChannel(kurmetd.address(), grpc::SslCredentials(options));
}

// Each method called with an empty request (every field at its default) under each
// authorization: UNAUTHENTICATED exactly where `guarded` says so.
void ExpectEveryMethodGuarded(const std::shared_ptr<grpc::Channel>& channel,
                              bool read_only_guarded) {
  for (const std::string& method : DeclaredMethods()) {
    const auto entry = MotionMethods().find(method);
    ASSERT_NE(entry, MotionMethods().end()) << method << ": no access declared in this test";
    const bool guarded = entry->second || read_only_guarded;
    const std::string path = "/" + method;
    for (const auto& [authorization, reason] : std::vector<std::pair<std::string, std::string>>{
             {"", "TOKEN_MISSING"},
             {"Basic " + std::string(kToken), "TOKEN_MISSING"},
             {"Bearer not-the-token", "TOKEN_INVALID"},
             {kBearer + "x", "TOKEN_INVALID"},
             {"Bearer", "TOKEN_MISSING"}}) {
      const grpc::Status status = CallRaw(channel, path, "", authorization);
      if (guarded) {
        EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
            << method << " with '" << authorization << "': " << status.error_message();
        EXPECT_EQ(ErrorInfoOf(status).reason, reason) << method << " with '" << authorization;
      } else {
        EXPECT_NE(status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
            << method << " is read-only: " << status.error_message();
      }
    }
    // The right token, the scheme in any case (RFC 6750): never UNAUTHENTICATED.
    for (const std::string& authorization : {kBearer, "bearer " + std::string(kToken)}) {
      const grpc::Status status = CallRaw(channel, path, "", authorization);
      EXPECT_NE(status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
          << method << " with the token: " << status.error_message();
    }
  }
}

TEST(Security, TlsConnectsWithItsCaAndNotWithout) {
  const auto dir = MakeTemporaryDirectory("tls");
  const TestCertificate certificate = MakeTestCertificate(dir);
  KurmetdProcess kurmetd({"--data-dir", (dir / "data").string(), "--tls-cert",
                          certificate.certificate.string(), "--tls-key", certificate.key.string()});
  {
    auto robot = v1::RobotService::NewStub(TlsChannel(kurmetd, certificate.certificate));
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::RobotStatus status;
    const grpc::Status call = robot->GetStatus(&context, v1::GetStatusRequest(), &status);
    EXPECT_TRUE(call.ok()) << call.error_message();
    EXPECT_EQ(status.backend(), "sim");
  }
  // The system's CAs do not know the test's certificate; plaintext is no TLS handshake.
  for (const auto& channel :
       {grpc::CreateChannel(kurmetd.address(), grpc::SslCredentials({})), PlainChannel(kurmetd)}) {
    auto robot = v1::RobotService::NewStub(channel);
    grpc::ClientContext context;
    SetDeadline(context, std::chrono::seconds(5));
    v1::RobotStatus status;
    EXPECT_EQ(robot->GetStatus(&context, v1::GetStatusRequest(), &status).error_code(),
              grpc::StatusCode::UNAVAILABLE);
  }
  EXPECT_EQ(kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0) << kurmetd.log();
}

TEST(Security, MotionAndJobCallsNeedTheTokenReadOnlyOnesDoNotByDefault) {
  const auto dir = MakeTemporaryDirectory("token");
  // The file's content is trimmed: a newline (echo > file) and spaces do not count.
  const auto token_file = WriteFile(dir / "token", std::string("  ") + kToken + "\n");
  KurmetdProcess kurmetd(
      {"--data-dir", (dir / "data").string(), "--auth-token-file", token_file.string()});
  ExpectEveryMethodGuarded(PlainChannel(kurmetd), false);
  EXPECT_EQ(kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0) << kurmetd.log();
}

TEST(Security, AuthReadOnlyGuardsEveryCallButHealthOverTls) {
  const auto dir = MakeTemporaryDirectory("token-read-only");
  const TestCertificate certificate = MakeTestCertificate(dir);
  const auto token_file = WriteFile(dir / "token", kToken);
  KurmetdProcess kurmetd({"--data-dir", (dir / "data").string(), "--auth-token-file",
                          token_file.string(), "--auth-read-only", "--tls-cert",
                          certificate.certificate.string(), "--tls-key", certificate.key.string()});
  const auto channel = TlsChannel(kurmetd, certificate.certificate);
  ExpectEveryMethodGuarded(channel, true);
  // A health probe needs no secret.
  EXPECT_TRUE(CallRaw(channel, "/grpc.health.v1.Health/Check", "").ok());
  EXPECT_EQ(kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0) << kurmetd.log();
}

TEST(Security, AnyClientWithTheTokenStopsARunningDropAndNoOtherCan) {
  const auto dir = MakeTemporaryDirectory("token-stop");
  const auto token_file = WriteFile(dir / "token", kToken);
  KurmetdProcess kurmetd({"--data-dir", (dir / "data").string(), "--realtime", "--auth-token-file",
                          token_file.string()});
  auto runner = v1::RobotService::NewStub(PlainChannel(kurmetd));
  SequenceCall call;
  grpc::ClientContext run_context;
  run_context.AddMetadata("authorization", kBearer);
  SetDeadline(run_context, std::chrono::seconds(60));
  std::thread run([&] { call = CallSequence(*runner, DropRequest(20.0), &run_context); });
  ASSERT_TRUE(WaitUntilRunning(*runner, 0.1));

  // Another client, another connection.
  auto other = v1::RobotService::NewStub(PlainChannel(kurmetd));
  {
    grpc::ClientContext context;
    SetDeadline(context, kCallDeadline);
    v1::StopResponse response;
    EXPECT_EQ(other->Stop(&context, v1::StopRequest(), &response).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(GetStatus(*other).motion_state(), v1::MOTION_STATE_RUNNING)
        << "a refused stop stops nothing";
  }
  grpc::ClientContext context;
  context.AddMetadata("authorization", kBearer);
  SetDeadline(context, kCallDeadline);
  v1::StopResponse response;
  const grpc::Status stop = other->Stop(&context, v1::StopRequest(), &response);
  run.join();
  ASSERT_TRUE(stop.ok()) << stop.error_message();
  EXPECT_TRUE(response.was_running());
  EXPECT_EQ(response.operation(), call.operation);
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::CANCELLED) << call.status.error_message();
  EXPECT_EQ(ErrorInfoOf(call.status).reason, "STOPPED");
  EXPECT_EQ(GetStatus(*other).motion_state(), v1::MOTION_STATE_IDLE);
  EXPECT_EQ(kurmetd.SignalAndWait(SIGTERM, std::chrono::seconds(30)), 0) << kurmetd.log();
}

// Each bad option: exit code 2, and stderr names the file or the option.
TEST(Security, BadSecurityOptionsExitTwoNamingTheFile) {
  const auto dir = MakeTemporaryDirectory("bad-security");
  const TestCertificate certificate = MakeTestCertificate(dir);
  const auto empty = WriteFile(dir / "empty-token", " \n\t\n");
  const auto spaced = WriteFile(dir / "spaced-token", "two words");
  const auto not_pem = WriteFile(dir / "not-pem.crt", "hello");
  const std::string missing = (dir / "no-such-token").string();
  const std::vector<std::string> base{"--listen", "127.0.0.1:0", "--data-dir",
                                      (dir / "data").string()};
  const auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), base.begin(), base.end());
    return RunKurmetdToExit(args);
  };
  for (const auto& [args, named] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--auth-token-file", empty.string()}, empty.string() + ": empty"},
           {{"--auth-token-file", spaced.string()}, spaced.string()},
           {{"--auth-token-file", missing}, missing + ": cannot be read"},
           {{"--auth-token-file", dir.string()}, dir.string() + ": is a directory"},
           {{"--auth-read-only"}, "--auth-read-only needs --auth-token-file"},
           {{"--tls-cert", certificate.certificate.string()}, "--tls-key"},
           {{"--tls-cert", not_pem.string(), "--tls-key", certificate.key.string()},
            not_pem.string()},
           {{"--tls-cert", certificate.certificate.string(), "--tls-key", not_pem.string()},
            not_pem.string()},
       }) {
    const KurmetdExit exit = run(args);
    EXPECT_EQ(exit.code, 2) << args.front() << ": " << exit.stderr_text;
    EXPECT_NE(exit.stderr_text.find(named), std::string::npos)
        << "stderr must say '" << named << "':\n"
        << exit.stderr_text;
  }
  // A key that is not the certificate's fails when the port is bound.
  const auto other_dir = dir / "other";
  std::filesystem::create_directories(other_dir);
  const TestCertificate other = MakeTestCertificate(other_dir);
  const KurmetdExit mismatch =
      run({"--tls-cert", certificate.certificate.string(), "--tls-key", other.key.string()});
  EXPECT_EQ(mismatch.code, 2) << mismatch.stderr_text;
  EXPECT_NE(mismatch.stderr_text.find("TLS key does not match"), std::string::npos)
      << mismatch.stderr_text;
}

}  // namespace
}  // namespace kurmet::testing
