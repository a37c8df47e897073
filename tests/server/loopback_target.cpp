// StartTarget() of the loopback binary: a real kurmetd process over TCP. Its teardown sends
// SIGTERM and requires exit code 0, so every test also checks a clean shutdown.
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include <csignal>

#include "tests/server/kurmetd_process.hpp"
#include "tests/server/server_target.hpp"

namespace kurmet::testing {
namespace {

class LoopbackTarget final : public ServerTarget {
 public:
  explicit LoopbackTarget(const TargetOptions& o)
      : data_dir_(o.data_dir.empty() ? MakeTemporaryDirectory("data") : o.data_dir),
        process_(Args(o, data_dir_)),
        channel_(grpc::CreateChannel(process_.address(), grpc::InsecureChannelCredentials())) {}

  ~LoopbackTarget() override {
    channel_.reset();
    const int code = process_.SignalAndWait(SIGTERM, std::chrono::seconds(30));
    EXPECT_EQ(code, 0) << "kurmetd did not exit cleanly on SIGTERM; its log:\n" << process_.log();
  }

  std::shared_ptr<grpc::Channel> channel() override { return channel_; }
  std::string kind() const override { return "loopback"; }
  const std::filesystem::path& data_dir() const override { return data_dir_; }

 private:
  static std::vector<std::string> Args(const TargetOptions& o, const std::filesystem::path& dir) {
    std::vector<std::string> args{"--data-dir", dir.string()};
    if (o.realtime) args.push_back("--realtime");
    args.insert(args.end(), o.extra_args.begin(), o.extra_args.end());
    return args;
  }

  std::filesystem::path data_dir_;
  KurmetdProcess process_;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace

std::unique_ptr<ServerTarget> StartTarget(const TargetOptions& options) {
  return std::make_unique<LoopbackTarget>(options);
}

}  // namespace kurmet::testing
