// A motion sequence (the drop today; the hop, jump and tuning runs later) as the control
// thread runs it. The sequence only decides the motor commands; the RobotOwner gives it a
// SequenceContext that sends them, paces the ticks, takes telemetry and tells it when to
// end, and it does the safe stop (motors holding) itself once the sequence returns.
#pragma once

#include <google/protobuf/any.pb.h>
#include <google/protobuf/timestamp.pb.h>

#include <memory>
#include <optional>
#include <string>

#include "kurmet/v1/robot_service.pb.h"
#include "plant/robot_interface.hpp"
#include "server/robot_backend.hpp"
#include "server/sequence_stream.hpp"
#include "server/telemetry_hub.hpp"

namespace kurmet::server {

/// What a running sequence may do; control thread only.
class SequenceContext {
 public:
  virtual ~SequenceContext() = default;
  virtual RobotBackend& backend() = 0;
  /// Takes telemetry of the robot as it is now, if a stream wants a sample at this tick.
  virtual void Sample() = 0;
  /// Sends the command for one control tick (paced to the wall clock with --realtime).
  /// False when the sequence must end now: a stop was requested or the robot faulted.
  virtual bool Tick(const plant::MotorCommand& command) = 0;
  /// Robot time since the sequence started, for GetStatus.
  virtual void ReportTime(double t_s) = 0;
};

class MotionSequence {
 public:
  virtual ~MotionSequence() = default;
  virtual const std::string& operation() const = 0;
  virtual v1::SequenceKind kind() const = 0;

  /// Runs on the control thread. Returns the response (packed summary) if the sequence ran
  /// to its end, nullopt if Tick() returned false or preparing the robot failed (then
  /// *failure says why, if it was not a stop).
  virtual std::optional<google::protobuf::Any> Run(SequenceContext& context,
                                                   std::string* failure) = 0;

  /// Every how many ticks the sequence's own stream wants a sample (0: none), and which.
  virtual long stream_decimation() const = 0;
  virtual SampleNeeds stream_needs() const = 0;
  virtual void OfferSample(const SharedSample& sample) = 0;

  /// Operation.metadata for the sequence in this state.
  virtual google::protobuf::Any Metadata(v1::MotionState state, double t_s,
                                         const google::protobuf::Timestamp& start_time,
                                         const google::protobuf::Timestamp* end_time) const = 0;
  /// Called once, after the robot reports idle.
  virtual void Finish(const SequenceOutcome& outcome) = 0;
};

}  // namespace kurmet::server
