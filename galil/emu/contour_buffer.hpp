// The contour buffer of contour mode (galil.md §2.5, cases 21-26): up to 511 segments of
// position increments (counts, per axis A-D), each lasting 2^DT samples and linearly
// interpolated one point per sample. The point of sample k of a segment of N samples is
// round(increment * k / N), so every sample moves by the difference of two such points and
// the segment adds exactly its increment (the rounding's remainder is carried to the next
// sample). The terminator (CD 0,0,0,0=0) takes a slot like a segment and ends the contour
// when it is reached.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>

#include "galil/data_record.hpp"

namespace kurmet::galil::emu {

using AxisCounts = std::array<std::int32_t, kNumAxes>;

struct ContourSegment {
  AxisCounts increment_counts{};
  /// The segment's DT (1-8): CD's =m, else the DT in force when CD was sent; 0 (only
  /// outside the controller): the DT given to Advance when it starts.
  int dt = 0;
  bool terminator = false;  // CD 0,0,0,0=0
};

class ContourBuffer {
 public:
  /// The buffer's segments (galil.md §2.5: _CM reads 511 when the buffer is empty).
  static constexpr int kCapacity = kContourBufferSegments;

  /// _CM: slots free. A segment frees its slot when it starts to run.
  int free_slots() const { return kCapacity - static_cast<int>(queue_.size()); }
  /// Queues a segment; false (nothing queued) when the buffer is full.
  bool Push(const ContourSegment& segment);
  /// Forgets every queued segment and the one running.
  void Clear();

  struct Step {
    AxisCounts increment_counts{};  // this sample's move of each axis' reference
    bool terminated = false;        // the terminator was reached: the contour is over
  };
  /// One servo sample of the running contour. current_dt: the DT for a segment without one.
  Step Advance(int current_dt);

  /// Whether a segment is running or queued (the terminator included).
  bool busy() const { return running_.has_value() || !queue_.empty(); }
  /// Segments completed since the last Clear() (the record's contour segment count).
  std::uint32_t segments_completed() const { return segments_completed_; }

 private:
  struct Running {
    ContourSegment segment;
    int samples = 0;  // 2^DT
    int done = 0;     // samples run so far
  };
  /// Ends the contour if the terminator is next and nothing runs.
  bool TakeTerminator();

  std::deque<ContourSegment> queue_;
  std::optional<Running> running_;
  std::uint32_t segments_completed_ = 0;
};

}  // namespace kurmet::galil::emu
