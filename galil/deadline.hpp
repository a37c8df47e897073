// Deadlines for the link's socket waits: a steady-clock time point some seconds ahead, and
// the milliseconds left until it as poll() takes them (rounded up, so that a wait never
// ends before its deadline; at least 0).
#pragma once

#include <chrono>

namespace kurmet::galil {

using SteadyClock = std::chrono::steady_clock;

inline SteadyClock::time_point DeadlineAfter(double seconds) {
  return SteadyClock::now() +
         std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(seconds));
}

inline int PollMillisecondsLeft(SteadyClock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::microseconds>(deadline - SteadyClock::now());
  if (left.count() <= 0) return 0;
  return static_cast<int>((left.count() + 999) / 1000);
}

}  // namespace kurmet::galil
