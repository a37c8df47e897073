// kurmet.v1.RobotService: a thin adapter between the RPCs and the RobotOwner. Handlers run
// on gRPC's threads; they validate, hand work to the control thread and stream what it
// produces, and never touch the robot themselves.
#pragma once

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>

#include "kurmet/v1/robot_service.grpc.pb.h"
#include "server/call_auth.hpp"
#include "server/operations.hpp"
#include "server/robot_owner.hpp"
#include "server/telemetry_hub.hpp"

namespace kurmet::server {

class RobotServiceImpl final : public v1::RobotService::Service {
 public:
  /// auth: who may call what (server/call_auth.hpp); config_dir: where specs find their
  /// files (the hopping configuration, the shipped rulebase); empty: the usual lookup
  /// (plant/config_location.hpp).
  RobotServiceImpl(RobotOwner& owner, TelemetryHub& hub, OperationStore& operations,
                   const CallAuth& auth, std::filesystem::path config_dir = {})
      : owner_(owner),
        hub_(hub),
        operations_(operations),
        auth_(auth),
        config_dir_(std::move(config_dir)) {}

  grpc::Status GetStatus(grpc::ServerContext* context, const v1::GetStatusRequest* request,
                         v1::RobotStatus* response) override;
  grpc::Status RunSequence(grpc::ServerContext* context, const v1::RunSequenceRequest* request,
                           grpc::ServerWriter<v1::SequenceUpdate>* writer) override;
  grpc::Status StreamTelemetry(grpc::ServerContext* context,
                               const v1::StreamTelemetryRequest* request,
                               grpc::ServerWriter<v1::TelemetrySample>* writer) override;
  grpc::Status Stop(grpc::ServerContext* context, const v1::StopRequest* request,
                    v1::StopResponse* response) override;

  /// Waits until every streaming handler has returned (after the owner has stopped and the
  /// hub has closed, at shutdown), so that their final status is on its way before the
  /// server tears the transports down. False at the deadline.
  bool WaitForStreamsToEnd(std::chrono::system_clock::time_point deadline);

 private:
  grpc::Status StreamSequence(grpc::ServerContext* context, const v1::RunSequenceRequest& request,
                              grpc::ServerWriter<v1::SequenceUpdate>* writer, std::string* note);
  grpc::Status RunTelemetry(grpc::ServerContext* context, const v1::StreamTelemetryRequest& request,
                            grpc::ServerWriter<v1::TelemetrySample>* writer, std::string* note);

  // Counts a streaming handler while it runs.
  class StreamGuard;

  RobotOwner& owner_;
  TelemetryHub& hub_;
  OperationStore& operations_;
  const CallAuth& auth_;
  const std::filesystem::path config_dir_;
  std::mutex streams_mutex_;
  std::condition_variable streams_ended_;
  int active_streams_ = 0;
};

}  // namespace kurmet::server
