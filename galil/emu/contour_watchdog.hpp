// #KWATCH, the controller-side safety of the KURMET link, implemented natively: the link
// downloads a program with the label #KWATCH (DL) and starts it with XQ #KWATCH,1. While it
// runs it watches the contour every sample; once the contour has run a segment, a running
// contour (not paused by DT -1) whose buffer is empty with no terminator received is
// starved, and kwdog consecutive starved samples (default kDefaultStarvedSamples) trip it:
// every motor off, the contour flushed, kwdtrip = 1 and kwdtime = TIME (the controller does
// that, emulated_controller.cpp). The TCP handle that issued the running CM closing trips it
// at once. Once the host has defined the variable kwarm (the link's program arms itself with
// kwarm = 1 after starting a contour and disarms with kwarm = 0 before ending it), only an
// armed watchdog counts; a trip sets kwarm = 0.
#pragma once

namespace kurmet::galil::emu {

/// The label XQ starts the watchdog with.
inline constexpr char kWatchdogLabel[] = "#KWATCH";
/// Starved samples before a trip when kwdog was never set (the brief's default: 4 samples,
/// 1.95 ms at TM 500).
inline constexpr double kDefaultStarvedSamples = 4;

class ContourWatchdog {
 public:
  void Start(int thread) {
    thread_ = thread;
    starved_samples_ = 0;
  }
  void Stop() { thread_ = -1; }
  bool running() const { return thread_ >= 0; }
  int thread() const { return thread_; }

  /// One sample: whether the contour was starved in it; true when the starved samples reach
  /// limit_samples (values below 1 act as 1): the watchdog trips.
  bool Observe(bool starved, double limit_samples) {
    if (!running()) return false;
    starved_samples_ = starved ? starved_samples_ + 1 : 0;
    const double limit = limit_samples < 1 ? 1 : limit_samples;
    if (static_cast<double>(starved_samples_) < limit) return false;
    starved_samples_ = 0;
    return true;
  }

 private:
  int thread_ = -1;  // the program thread running #KWATCH, -1: none
  long starved_samples_ = 0;
};

}  // namespace kurmet::galil::emu
