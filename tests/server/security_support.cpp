#include "tests/server/security_support.hpp"

#include <grpcpp/client_context.h>
#include <grpcpp/generic/generic_stub.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <future>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace kurmet::testing {
namespace {

// How long a program run to its exit may take (kurmetd under ASan on a loaded machine
// starts in a few seconds); then it is killed.
constexpr std::chrono::seconds kRunTimeout{60};

// Runs argv to its exit, its stderr into output; returns its exit code, or -1000 if it was
// still running after kRunTimeout (a kurmetd that started instead of refusing its options).
int RunToExit(const std::vector<std::string>& args, const std::filesystem::path& output) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<std::string> strings = args;
    std::vector<char*> argv;
    for (auto& s : strings) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (!freopen(output.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(126);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + kRunTimeout;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TestCertificate MakeTestCertificate(const std::filesystem::path& dir) {
  TestCertificate made{dir / "server.crt", dir / "server.key"};
  const std::filesystem::path log = dir / "openssl.log";
  const int code =
      RunToExit({"openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt",
                 "ec_paramgen_curve:prime256v1", "-nodes", "-days", "1", "-subj", "/CN=localhost",
                 "-addext", "subjectAltName=DNS:localhost,IP:127.0.0.1", "-keyout",
                 made.key.string(), "-out", made.certificate.string()},
                log);
  if (code != 0) {
    throw std::runtime_error("openssl req failed (" + std::to_string(code) +
                             "): " + ReadWholeFile(log));
  }
  return made;
}

std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  std::filesystem::permissions(
      path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  return path;
}

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

KurmetdExit RunKurmetdToExit(const std::vector<std::string>& args) {
  char pattern[] = "/tmp/kurmet-test-kurmetd-stderr-XXXXXX";
  const int fd = mkstemp(pattern);
  if (fd >= 0) close(fd);
  std::vector<std::string> all{KURMET_KURMETD_PATH};
  all.insert(all.end(), args.begin(), args.end());
  KurmetdExit exit;
  exit.code = RunToExit(all, pattern);
  exit.stderr_text = ReadWholeFile(pattern);
  std::filesystem::remove(pattern);
  return exit;
}

std::string MethodPath(const std::string& service, const std::string& method) {
  return "/" + service + "/" + method;
}

grpc::Status CallRaw(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                     const std::string& request_bytes, const std::string& authorization,
                     std::chrono::milliseconds deadline) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + deadline);
  if (!authorization.empty()) context.AddMetadata("authorization", authorization);
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, method, grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status status) { done.set_value(std::move(status)); });
  return done.get_future().get();
}

std::string StringFieldBytes(const std::string& value, int field_number) {
  std::string bytes(1, static_cast<char>(field_number << 3 | 2));  // length-delimited
  for (std::size_t n = value.size();; n >>= 7) {
    if (n < 0x80) {
      bytes += static_cast<char>(n);
      break;
    }
    bytes += static_cast<char>((n & 0x7F) | 0x80);
  }
  return bytes + value;
}

}  // namespace kurmet::testing
