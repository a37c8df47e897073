// kurmetctl's channel to kurmetd: plaintext or TLS, and the token every call carries when
// the server wants one (kurmetd --auth-token-file; server/call_auth.hpp).
#pragma once

#include <grpcpp/channel.h>

#include <filesystem>
#include <memory>
#include <string>

namespace kurmet::ctl {

struct ChannelSecurity {
  std::filesystem::path token_file;  // --token-file: each call sends its Bearer token
  std::filesystem::path tls_ca;      // --tls-ca: TLS, the server's certificate checked by it
  bool tls = false;                  // --tls: TLS, checked by the system's root certificates
};

/// The channel to address. Throws std::runtime_error naming a file that cannot be read (or
/// a token file that holds no token).
std::shared_ptr<grpc::Channel> ConnectToServer(const std::string& address,
                                               const ChannelSecurity& security);

}  // namespace kurmet::ctl
