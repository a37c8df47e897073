// kurmetd's TLS (--tls-cert, --tls-key): the server's certificate chain and private key, in
// PEM, as gRPC server credentials. Clients are not asked for certificates; who may move the
// robot is the token's business (server/call_auth.hpp).
#pragma once

#include <grpcpp/security/server_credentials.h>

#include <filesystem>
#include <memory>

namespace kurmet::server {

/// grpc::SslServerCredentials with this certificate chain and key. Throws
/// std::runtime_error naming the file that cannot be read or holds no PEM block of its
/// kind; a key that does not match the certificate fails when the port is bound.
std::shared_ptr<grpc::ServerCredentials> TlsServerCredentials(
    const std::filesystem::path& certificate_chain, const std::filesystem::path& private_key);

}  // namespace kurmet::server
