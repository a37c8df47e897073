#include "galil/emu/contour_buffer.hpp"

#include <cmath>

namespace kurmet::galil::emu {
namespace {

/// The interpolated point of sample k of n: round(increment * k / n), exact at k = n.
std::int64_t InterpolatedPoint(std::int32_t increment, int k, int n) {
  return std::llround(static_cast<double>(increment) * k / n);
}

}  // namespace

bool ContourBuffer::Push(const ContourSegment& segment) {
  if (free_slots() <= 0) return false;
  queue_.push_back(segment);
  return true;
}

void ContourBuffer::Clear() {
  queue_.clear();
  running_.reset();
  segments_completed_ = 0;
}

bool ContourBuffer::TakeTerminator() {
  if (running_ || queue_.empty() || !queue_.front().terminator) return false;
  queue_.pop_front();
  return true;
}

ContourBuffer::Step ContourBuffer::Advance(int current_dt) {
  Step step;
  if (TakeTerminator()) {
    step.terminated = true;
    return step;
  }
  if (!running_ && !queue_.empty()) {
    const ContourSegment next = queue_.front();
    queue_.pop_front();
    const int dt = next.dt > 0 ? next.dt : current_dt;
    running_ = Running{next, 1 << dt, 0};
  }
  if (!running_) return step;  // starved: the reference stays where it is
  Running& r = *running_;
  ++r.done;
  for (int a = 0; a < kNumAxes; ++a) {
    const std::int32_t increment = r.segment.increment_counts[a];
    step.increment_counts[a] =
        static_cast<std::int32_t>(InterpolatedPoint(increment, r.done, r.samples) -
                                  InterpolatedPoint(increment, r.done - 1, r.samples));
  }
  if (r.done == r.samples) {
    running_.reset();
    ++segments_completed_;
    step.terminated = TakeTerminator();  // drained up to the terminator: over this sample
  }
  return step;
}

}  // namespace kurmet::galil::emu
