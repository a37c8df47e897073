// StartTarget() of the in-process binary: the same ServerRuntime kurmetd runs, reached
// through its in-process channel (what kurmetctl --local does).
#include "server/server_runtime.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

class InProcessTarget final : public ServerTarget {
 public:
  explicit InProcessTarget(const TargetOptions& o)
      : data_dir_(o.data_dir.empty() ? MakeTemporaryDirectory("data") : o.data_dir),
        runtime_(Options(o, data_dir_)),
        channel_(runtime_.InProcessChannel()) {}

  ~InProcessTarget() override {
    channel_.reset();
    runtime_.Shutdown();
  }

  std::shared_ptr<grpc::Channel> channel() override { return channel_; }
  std::string kind() const override { return "in-process"; }
  const std::filesystem::path& data_dir() const override { return data_dir_; }

 private:
  static server::ServerOptions Options(const TargetOptions& o, const std::filesystem::path& dir) {
    server::ServerOptions options;
    options.listen_address.clear();
    options.data_dir = dir;
    options.realtime = o.realtime;
    return options;
  }

  std::filesystem::path data_dir_;
  server::ServerRuntime runtime_;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace

std::unique_ptr<ServerTarget> StartTarget(const TargetOptions& options) {
  return std::make_unique<InProcessTarget>(options);
}

}  // namespace kurmet::testing
