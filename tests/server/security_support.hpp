// Helpers of the security and hostile-client tests (tests/server/security_test.cpp,
// hostile_client_test.cpp): a self-signed certificate made by the openssl program, kurmetd
// run to its exit with its stderr, token files, and any method called by name with raw
// request bytes.
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/support/status.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace kurmet::testing {

/// A self-signed certificate (an EC P-256 key) for localhost and 127.0.0.1, valid for a
/// day: the server's certificate and the client's CA at once.
struct TestCertificate {
  std::filesystem::path certificate;  // PEM
  std::filesystem::path key;          // PEM, mode 600
};
/// Made in dir by `openssl req -x509`; throws std::runtime_error if openssl fails.
TestCertificate MakeTestCertificate(const std::filesystem::path& dir);

/// A file holding text (mode 600).
std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text);

/// The file's text.
std::string ReadWholeFile(const std::filesystem::path& path);

/// kurmetd run with these arguments until it exits: its exit code and stderr; -1000 if
/// it ran on for a minute (then it was killed).
struct KurmetdExit {
  int code = -1;
  std::string stderr_text;
};
KurmetdExit RunKurmetdToExit(const std::vector<std::string>& args);

/// "/" + service + "/" + method, the path gRPC calls it by.
std::string MethodPath(const std::string& service, const std::string& method);

/// One call of method (a unary or server-streaming one: the server's answer must be its
/// status before any message, or a single message) with this serialized request and, when
/// authorization is not empty, that metadata; the call's status.
grpc::Status CallRaw(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                     const std::string& request_bytes, const std::string& authorization = {},
                     std::chrono::milliseconds deadline = std::chrono::seconds(30));

/// A protobuf string field (number 1 by default) as wire bytes, whatever the bytes are
/// (the generated serializer would refuse invalid UTF-8).
std::string StringFieldBytes(const std::string& value, int field_number = 1);

}  // namespace kurmet::testing
