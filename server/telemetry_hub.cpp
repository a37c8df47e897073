#include "server/telemetry_hub.hpp"

#include <algorithm>

namespace kurmet::server {

TelemetryHub::Subscription::Subscription(long decimation, SampleNeeds needs, std::size_t capacity)
    : decimation_(std::max(1L, decimation)),
      needs_(needs),
      capacity_(std::max<std::size_t>(1, capacity)) {}

bool TelemetryHub::Subscription::Pop(std::chrono::milliseconds timeout, SharedSample* sample,
                                     std::uint64_t* dropped_total) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return !queue_.empty() || closed_; });
  if (dropped_total) *dropped_total = dropped_;
  if (queue_.empty()) return false;
  *sample = std::move(queue_.front());
  queue_.pop_front();
  return true;
}

bool TelemetryHub::Subscription::closed() const {
  std::lock_guard lock(mutex_);
  return closed_ && queue_.empty();
}

void TelemetryHub::Subscription::Offer(const SharedSample& sample) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    // A live view wants the newest samples: make room by dropping the oldest.
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(sample);
  }
  ready_.notify_one();
}

void TelemetryHub::Subscription::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::shared_ptr<TelemetryHub::Subscription> TelemetryHub::Subscribe(long decimation,
                                                                    SampleNeeds needs,
                                                                    std::size_t capacity) {
  auto subscription = std::make_shared<Subscription>(decimation, needs, capacity);
  std::lock_guard lock(mutex_);
  if (closed_) {
    subscription->Close();
  } else {
    subscriptions_.push_back(subscription);
  }
  return subscription;
}

SampleNeeds TelemetryHub::NeedsAt(long tick) {
  SampleNeeds needs;
  std::lock_guard lock(mutex_);
  std::erase_if(subscriptions_, [](const auto& weak) { return weak.expired(); });
  for (const auto& weak : subscriptions_) {
    if (auto s = weak.lock(); s && tick % s->decimation_ == 0) {
      needs.ground_truth |= s->needs_.ground_truth;
      needs.sensors |= s->needs_.sensors;
    }
  }
  return needs;
}

void TelemetryHub::Publish(long tick, const SharedSample& sample) {
  std::lock_guard lock(mutex_);
  for (const auto& weak : subscriptions_) {
    auto s = weak.lock();
    if (!s || tick % s->decimation_ != 0) continue;
    if (s->needs_.ground_truth && !sample->ground_truth) continue;
    if (s->needs_.sensors && !sample->sensors) continue;
    s->Offer(sample);
  }
}

void TelemetryHub::Close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  for (const auto& weak : subscriptions_) {
    if (auto s = weak.lock()) s->Close();
  }
  subscriptions_.clear();
}

}  // namespace kurmet::server
