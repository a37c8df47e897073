// The calling thread at a SCHED_FIFO priority while the object lives, back to ordinary
// scheduling after. Tests that drive or watch real-time processes (galil-emu, kurmetd with a
// Galil) use it so that a loaded machine does not starve them. Without the privilege the
// thread stays as it is and the tests run less robustly.
#pragma once

#include <pthread.h>
#include <sched.h>

namespace kurmet::testing {

class RealTimeThread {
 public:
  explicit RealTimeThread(int priority) {
    sched_param p{};
    p.sched_priority = priority;
    raised_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  }
  ~RealTimeThread() {
    sched_param p{};
    if (raised_) pthread_setschedparam(pthread_self(), SCHED_OTHER, &p);
  }
  RealTimeThread(const RealTimeThread&) = delete;
  RealTimeThread& operator=(const RealTimeThread&) = delete;

 private:
  bool raised_ = false;
};

}  // namespace kurmet::testing
