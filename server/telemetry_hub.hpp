// Fan-out of telemetry from the control thread to any number of StreamTelemetry calls.
// Publishing never blocks on a reader: every subscription has a bounded buffer, and when a
// reader falls behind its oldest samples are dropped (and counted), so a slow client costs
// the control thread one short lock per sample and nothing else.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "server/robot_sample.hpp"

namespace kurmet::server {

/// Which samples a subscriber wants (the control thread takes only what someone wants).
struct SampleNeeds {
  bool ground_truth = false;
  bool sensors = false;
  bool any() const { return ground_truth || sensors; }
};

class TelemetryHub {
 public:
  /// One reader's view: a bounded queue filled by Publish(), drained by Pop().
  class Subscription {
   public:
    Subscription(long decimation, SampleNeeds needs, std::size_t capacity);
    /// Waits up to timeout for a sample. False on timeout or once the hub is closed and the
    /// queue is empty. *dropped_total: samples this subscription has lost so far.
    bool Pop(std::chrono::milliseconds timeout, SharedSample* sample, std::uint64_t* dropped_total);
    bool closed() const;

   private:
    friend class TelemetryHub;
    void Offer(const SharedSample& sample);
    void Close();

    const long decimation_;
    const SampleNeeds needs_;
    const std::size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<SharedSample> queue_;
    std::uint64_t dropped_ = 0;
    bool closed_ = false;
  };

  /// decimation: every how many control ticks a sample is taken (>= 1). The subscription
  /// ends when the returned pointer is released.
  std::shared_ptr<Subscription> Subscribe(long decimation, SampleNeeds needs, std::size_t capacity);

  /// What the subscribers want at this control tick (counted from the server's start).
  SampleNeeds NeedsAt(long tick);
  /// Hands the sample to every subscriber due at this tick whose needs it covers.
  void Publish(long tick, const SharedSample& sample);
  /// Ends every subscription (server shutdown): readers drain what is queued, then stop.
  void Close();

 private:
  std::mutex mutex_;
  std::vector<std::weak_ptr<Subscription>> subscriptions_;
  bool closed_ = false;
};

}  // namespace kurmet::server
