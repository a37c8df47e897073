#include "clients/kurmetctl/server_channel.hpp"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/client_interceptor.h>

#include <vector>

#include "server/call_auth.hpp"
#include "server/small_file.hpp"

namespace kurmet::ctl {
namespace {

// A CA bundle larger than this is not one.
constexpr std::size_t kMaxCaBytes = 1 << 20;

// Adds `authorization: Bearer <token>` to every call's initial metadata. A channel
// interceptor rather than call credentials: gRPC sends call credentials over TLS only,
// and a token on a plaintext loopback channel is still worth having.
class BearerTokenInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit BearerTokenInterceptor(std::string value) : value_(std::move(value)) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    using grpc::experimental::InterceptionHookPoints;
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace("authorization", value_);
    }
    methods->Proceed();
  }

 private:
  const std::string value_;
};

class BearerTokenFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenFactory(const std::string& token) : value_("Bearer " + token) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo* /*info*/) override {
    return new BearerTokenInterceptor(value_);
  }

 private:
  const std::string value_;
};

}  // namespace

std::shared_ptr<grpc::Channel> ConnectToServer(const std::string& address,
                                               const ChannelSecurity& security) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (security.tls || !security.tls_ca.empty()) {
    grpc::SslCredentialsOptions options;  // empty roots: the system's
    if (!security.tls_ca.empty()) {
      options.pem_root_certs = server::ReadSmallFile(security.tls_ca, kMaxCaBytes, "TLS CA file");
    }
    credentials = grpc::SslCredentials(options);
  }
  if (security.token_file.empty()) return grpc::CreateChannel(address, credentials);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> factories;
  factories.push_back(
      std::make_unique<BearerTokenFactory>(server::ReadTokenFile(security.token_file)));
  return grpc::experimental::CreateCustomChannelWithInterceptors(
      address, credentials, grpc::ChannelArguments(), std::move(factories));
}

}  // namespace kurmet::ctl
