// One accepted motion sequence, as the RPC thread hands it to the control thread: its
// Operation name, its kind and spec, what its caller's stream wants, and the stream itself.
// Every kind is run the same way (RobotOwner, control::RunController).
#pragma once

#include <google/protobuf/any.pb.h>
#include <google/protobuf/timestamp.pb.h>

#include <memory>
#include <string>

#include "control/sequence_kind.hpp"
#include "kurmet/v1/robot_service.pb.h"
#include "server/sequence_stream.hpp"
#include "server/telemetry_hub.hpp"

namespace kurmet::server {

struct SequenceJob {
  std::string operation;
  const control::SequenceKind* kind = nullptr;
  std::unique_ptr<control::SequenceSpec> spec;  // validated
  v1::RunSequenceRequest request;               // as run: every spec field resolved
  std::string backend;
  long stream_decimation = 0;  // every how many ticks the caller's stream wants a sample
  SampleNeeds stream_needs;
  std::shared_ptr<SequenceStream> stream;

  /// Operation.metadata (a SequenceMetadata) for the sequence in this state.
  google::protobuf::Any Metadata(v1::MotionState state, double t_s,
                                 const google::protobuf::Timestamp& start_time,
                                 const google::protobuf::Timestamp* end_time) const;
};

}  // namespace kurmet::server
