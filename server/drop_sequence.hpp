// The drop test (thesis Sec. 2.5.2) as a motion sequence: the same steps as plant::RunDrop
// (held pose, constant holding setpoints, the hop event detector on every tick), driven
// through the RobotInterface one tick at a time so that it can be stopped at any tick.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plant/drop_test.hpp"
#include "server/motion_sequence.hpp"

namespace kurmet::server {

class DropSequence final : public MotionSequence {
 public:
  /// telemetry_decimation 0: no samples in the stream.
  DropSequence(std::string operation, plant::DropSettings settings, long telemetry_decimation,
               SampleNeeds telemetry_needs, std::shared_ptr<SequenceStream> stream);

  const std::string& operation() const override { return operation_; }
  v1::SequenceKind kind() const override { return v1::SEQUENCE_KIND_DROP; }
  std::optional<google::protobuf::Any> Run(SequenceContext& context, std::string* failure) override;
  long stream_decimation() const override { return telemetry_decimation_; }
  SampleNeeds stream_needs() const override { return telemetry_needs_; }
  void OfferSample(const SharedSample& sample) override { stream_->PushSample(sample); }
  google::protobuf::Any Metadata(v1::MotionState state, double t_s,
                                 const google::protobuf::Timestamp& start_time,
                                 const google::protobuf::Timestamp* end_time) const override;
  void Finish(const SequenceOutcome& outcome) override { stream_->Finish(outcome); }

  const plant::DropSettings& settings() const { return settings_; }

 private:
  const std::string operation_;
  const plant::DropSettings settings_;
  const long telemetry_decimation_;
  const SampleNeeds telemetry_needs_;
  std::shared_ptr<SequenceStream> stream_;
  std::string backend_name_;
};

/// HopEvent <-> proto.
v1::HopEvent ToProto(const plant::HopEvent& event);
v1::DropRequest ToProto(const plant::DropSettings& settings, long telemetry_decimation,
                        v1::TelemetrySource source);

}  // namespace kurmet::server
