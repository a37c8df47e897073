#include "server/call_end.hpp"

#include <algorithm>

namespace kurmet::server {

StopReason ClassifyCallEnd(std::chrono::system_clock::time_point deadline,
                           std::chrono::system_clock::time_point call_start,
                           std::chrono::system_clock::time_point now) {
  using Duration = std::chrono::duration<double>;
  if (deadline == std::chrono::system_clock::time_point::max()) return StopReason::kClientCancelled;
  if (deadline <= now) return StopReason::kDeadlineExceeded;
  const Duration window =
      std::min(Duration(kMaxDeadlineSkew), Duration(deadline - call_start) * kDeadlineSkewFraction);
  return Duration(deadline - now) <= window ? StopReason::kDeadlineExceeded
                                            : StopReason::kClientCancelled;
}

}  // namespace kurmet::server
