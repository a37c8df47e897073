#include "server/sequence_stream.hpp"

namespace kurmet::server {

void SequenceStream::PushEvent(const control::HopEvent& event) {
  {
    std::lock_guard lock(mutex_);
    items_.emplace_back(event);
  }
  ready_.notify_one();
}

void SequenceStream::PushSample(SharedSample sample) {
  {
    std::lock_guard lock(mutex_);
    // A record wants its beginning intact: when full, the new sample is the one lost.
    if (samples_queued_ >= sample_capacity_) {
      ++samples_dropped_;
      return;
    }
    ++samples_queued_;
    items_.emplace_back(std::move(sample));
  }
  ready_.notify_one();
}

void SequenceStream::PushStep(StepUpdate step) {
  {
    std::lock_guard lock(mutex_);
    items_.emplace_back(std::move(step));
  }
  ready_.notify_one();
}

void SequenceStream::Finish(SequenceOutcome outcome) {
  {
    std::lock_guard lock(mutex_);
    outcome_ = std::move(outcome);
  }
  ready_.notify_all();
}

bool SequenceStream::Wait(std::chrono::milliseconds timeout, std::vector<Item>* items,
                          SequenceOutcome* outcome) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return !items_.empty() || outcome_.has_value(); });
  for (Item& item : items_) {
    if (std::holds_alternative<SharedSample>(item)) --samples_queued_;
    items->push_back(std::move(item));
  }
  items_.clear();
  if (!outcome_) return false;
  *outcome = *outcome_;
  return true;
}

std::uint64_t SequenceStream::samples_dropped() const {
  std::lock_guard lock(mutex_);
  return samples_dropped_;
}

}  // namespace kurmet::server
