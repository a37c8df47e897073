// The stream of one running sequence, from the control thread to the RPC thread that
// started it: hop events and the kind's step records (never dropped), the sequence's own telemetry
// samples (bounded: when the reader falls behind, new samples are dropped and counted, so the
// control thread never waits) and, last, the outcome.
#pragma once

#include <google/protobuf/any.pb.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <variant>
#include <vector>

#include "control/hop_events.hpp"
#include "kurmet/v1/robot_service.pb.h"
#include "server/robot_sample.hpp"
#include "server/status_details.hpp"

namespace kurmet::server {

/// How a sequence ended: its response, or why it did not finish.
struct SequenceOutcome {
  std::optional<ServiceError> error;  // unset: it ran to its end
  google::protobuf::Any response;     // the sequence's summary, when it ran to its end
  // A controller fault: the SequenceResult of what was reached (the hops made before a fall),
  // sent before the error; empty otherwise.
  std::optional<google::protobuf::Any> partial_response;
};

/// A kind's step record (one per hop), ready to send.
using StepUpdate = std::shared_ptr<const v1::SequenceUpdate>;

class SequenceStream {
 public:
  using Item = std::variant<control::HopEvent, SharedSample, StepUpdate>;

  explicit SequenceStream(std::size_t sample_capacity) : sample_capacity_(sample_capacity) {}

  void PushEvent(const control::HopEvent& event);
  void PushSample(SharedSample sample);
  void PushStep(StepUpdate step);
  void Finish(SequenceOutcome outcome);

  /// Waits up to timeout for news; appends what is queued to *items. Returns true once the
  /// sequence has finished and every item has been handed out (then *outcome is filled).
  bool Wait(std::chrono::milliseconds timeout, std::vector<Item>* items, SequenceOutcome* outcome);
  std::uint64_t samples_dropped() const;

 private:
  const std::size_t sample_capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Item> items_;
  std::size_t samples_queued_ = 0;
  std::uint64_t samples_dropped_ = 0;
  std::optional<SequenceOutcome> outcome_;
};

}  // namespace kurmet::server
