#include "server/tls_credentials.hpp"

#include <stdexcept>
#include <string>

#include "server/small_file.hpp"

namespace kurmet::server {
namespace {

// A certificate chain or a key larger than this is not one.
constexpr std::size_t kMaxPemBytes = 1 << 20;

// The file, which must hold marker: the end of a PEM block's BEGIN line.
std::string ReadPem(const std::filesystem::path& path, const std::string& what,
                    const std::string& marker) {
  std::string pem = ReadSmallFile(path, kMaxPemBytes, what);
  if (pem.find(marker) == std::string::npos) {
    throw std::runtime_error(what + " " + path.string() + ": no PEM block '-----BEGIN ..." +
                             marker + "'");
  }
  return pem;
}

}  // namespace

std::shared_ptr<grpc::ServerCredentials> TlsServerCredentials(
    const std::filesystem::path& certificate_chain, const std::filesystem::path& private_key) {
  grpc::SslServerCredentialsOptions options;  // no client certificates asked
  // PRIVATE KEY-----: PKCS #8, RSA and EC keys alike.
  options.pem_key_cert_pairs.push_back(
      {ReadPem(private_key, "TLS key", "PRIVATE KEY-----"),
       ReadPem(certificate_chain, "TLS certificate", "CERTIFICATE-----")});
  return grpc::SslServerCredentials(options);
}

}  // namespace kurmet::server
