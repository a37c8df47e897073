#include "server/call_auth.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "server/small_file.hpp"
#include "server/status_details.hpp"

namespace kurmet::server {
namespace {

// A token file larger than this is not a token (and would not fit in the call's metadata).
constexpr std::size_t kMaxTokenFileBytes = 4096;
constexpr std::string_view kScheme = "bearer ";

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

std::string_view Trimmed(std::string_view text) {
  while (!text.empty() && IsSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsSpace(text.back())) text.remove_suffix(1);
  return text;
}

// The token of "Bearer <token>" (the scheme in any case, RFC 6750 §2.1); nullopt if the
// value is not one.
std::optional<std::string_view> BearerToken(std::string_view value) {
  if (value.size() < kScheme.size()) return std::nullopt;
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(value[i])) != kScheme[i]) return std::nullopt;
  }
  return Trimmed(value.substr(kScheme.size()));
}

grpc::Status Unauthenticated(const char* reason_code, const std::string& message) {
  return ToGrpcStatus(ServiceError{grpc::StatusCode::UNAUTHENTICATED, reason_code, message, {}});
}

}  // namespace

CallAuth::CallAuth(std::string token, bool read_only_too)
    : token_(std::move(token)), read_only_too_(read_only_too) {}

std::string ReadTokenFile(const std::filesystem::path& path) {
  const std::string text = ReadSmallFile(path, kMaxTokenFileBytes, "token file");
  const std::string token(Trimmed(text));
  if (token.empty()) throw std::runtime_error("token file " + path.string() + ": empty");
  const bool printable = std::all_of(token.begin(), token.end(), [](char c) {
    return static_cast<unsigned char>(c) > 0x20 && static_cast<unsigned char>(c) < 0x7F;
  });
  if (!printable) {
    throw std::runtime_error("token file " + path.string() +
                             ": the token must be printable ASCII without spaces");
  }
  return token;
}

bool ReadableByOthers(const std::filesystem::path& path) {
  using std::filesystem::perms;
  std::error_code error;
  const perms permissions = std::filesystem::status(path, error).permissions();
  return !error && (permissions & (perms::group_read | perms::others_read)) != perms::none;
}

std::optional<grpc::Status> CallAuth::Refusal(const grpc::ServerContext& context,
                                              Access access) const {
  if (token_.empty() || (access == Access::kReadOnly && !read_only_too_)) return std::nullopt;
  const auto& metadata = context.client_metadata();
  const auto found = metadata.find("authorization");
  if (found == metadata.end()) {
    return Unauthenticated(reason::kTokenMissing,
                           "this call needs the metadata 'authorization: Bearer <token>' "
                           "(kurmetctl --token-file)");
  }
  const auto offered = BearerToken(std::string_view(found->second.data(), found->second.size()));
  if (!offered) {
    return Unauthenticated(reason::kTokenMissing,
                           "the authorization metadata is not 'Bearer <token>'");
  }
  if (!ConstantTimeEquals(*offered, token_)) {
    return Unauthenticated(reason::kTokenInvalid, "the token is not this server's");
  }
  return std::nullopt;
}

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  // Every byte of b is looked at whatever a holds; a shorter a reads as zeros.
  volatile unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const unsigned char offered = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    difference = difference | (offered ^ static_cast<unsigned char>(b[i]));
  }
  return difference == 0;
}

}  // namespace kurmet::server
