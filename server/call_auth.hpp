// Who may make which call. With a token (kurmetd --auth-token-file), every call that moves
// the robot or creates, cancels or deletes a job or an operation must carry the metadata
// `authorization: Bearer <token>`, and with --auth-read-only every other call of the
// robot, tuner and operations services too; otherwise it ends UNAUTHENTICATED before it
// does anything. Every handler of those services asks Refusal() first, naming its access
// (tests/server/auth_test.cpp calls every method of the three services to hold each one
// to its access). Health and reflection stay open: a probe needs no secret, and the schema
// is public. A stop is a motion call: any client holding the token can stop the robot at
// any time, and no other.
#pragma once

#include <grpcpp/server_context.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace kurmet::server {

enum class Access {
  kMotion,    // moves the robot, or creates / cancels / deletes a job or an operation
  kReadOnly,  // status, telemetry, get / list / wait / watch
};

class CallAuth {
 public:
  /// No token: every call is admitted.
  CallAuth() = default;
  /// token: non-empty; read_only_too: the read-only calls need it as well.
  CallAuth(std::string token, bool read_only_too);

  bool enabled() const { return !token_.empty(); }
  bool read_only_too() const { return read_only_too_; }

  /// nullopt: the call may go on. Otherwise UNAUTHENTICATED, ErrorInfo reason TOKEN_MISSING
  /// (no authorization metadata, or not a Bearer one) or TOKEN_INVALID (another token).
  std::optional<grpc::Status> Refusal(const grpc::ServerContext& context, Access access) const;

 private:
  std::string token_;
  bool read_only_too_ = false;
};

/// The token in a token file (kurmetd --auth-token-file, kurmetctl --token-file): its
/// content without leading and trailing whitespace. Throws std::runtime_error naming the
/// file if it cannot be read, is empty, or the token is not printable ASCII without spaces
/// (it travels in an HTTP/2 header).
std::string ReadTokenFile(const std::filesystem::path& path);

/// Whether others than the file's owner may read it (a token file should be mode 600).
bool ReadableByOthers(const std::filesystem::path& path);

/// a == b in a time that depends on the size of b alone (the expected token), not on where
/// the first difference is.
bool ConstantTimeEquals(std::string_view a, std::string_view b);

}  // namespace kurmet::server
