// kurmet-galil-link-bench: the host's control tick on the Galil link against a running
// controller (galil-emu over loopback, or the robot's DMC-4040 with the amplifiers off),
// printed as Markdown (docs/PERFORMANCE.md §4). The link is paced by the controller's sample
// counter, so what is measured is the host's wall-clock period between the ends of two
// Writes: its p50, p99 and worst deviation from the segment time. The baseline, measured in
// the same run on the same thread, is a loop that only sleeps to absolute deadlines one
// segment apart: the jitter the host's scheduler alone gives.
//
//   kurmet-galil-link-bench --connect HOST:PORT [--ticks N] [--rt-priority P]
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "galil/galil_link.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"

namespace {

using namespace kurmet;
using Clock = std::chrono::steady_clock;

struct Jitter {
  double p50_us = 0, p99_us = 0, worst_us = 0;  // |period - segment|
  double mean_period_us = 0;
};

Jitter Summarise(const std::vector<double>& periods_s, double segment_s) {
  std::vector<double> deviation;
  double total = 0;
  for (double p : periods_s) {
    deviation.push_back(std::abs(p - segment_s) * 1e6);
    total += p;
  }
  std::sort(deviation.begin(), deviation.end());
  const auto at = [&](double q) {
    return deviation[std::min(deviation.size() - 1,
                              static_cast<std::size_t>(q * static_cast<double>(deviation.size())))];
  };
  return {at(0.50), at(0.99), deviation.back(),
          total / static_cast<double>(periods_s.size()) * 1e6};
}

/// Sleeping to absolute deadlines one segment apart, nothing else.
std::vector<double> SleepOnly(int ticks, double segment_s) {
  std::vector<double> periods;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  auto last = Clock::now();
  const long step_ns = std::lround(segment_s * 1e9);
  for (int k = 0; k < ticks; ++k) {
    next.tv_nsec += step_ns;
    while (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const auto now = Clock::now();
    periods.push_back(std::chrono::duration<double>(now - last).count());
    last = now;
  }
  return periods;
}

int Usage() {
  std::fprintf(
      stderr, "usage: kurmet-galil-link-bench --connect HOST:PORT [--ticks N] [--rt-priority P]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string address;
  int ticks = 5000;
  int priority = 50;  // kurmetd's control thread with --robot galil://
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return Usage();
    const std::string value = argv[++i];
    if (flag == "--connect") {
      address = value;
    } else if (flag == "--ticks") {
      ticks = std::max(100, std::atoi(value.c_str()));
    } else if (flag == "--rt-priority") {
      priority = std::atoi(value.c_str());
    } else {
      return Usage();
    }
  }
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos) return Usage();
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "warning: SCHED_FIFO %d refused; measuring without it\n", priority);
      priority = 0;
    }
  }
  galil::GalilConfig config = galil::LoadGalilConfig(galil::DefaultGalilConfigPath());
  config.host = address.substr(0, colon);
  config.tcp_port = std::atoi(address.c_str() + colon + 1);
  config.udp_port = config.tcp_port;
  auto model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath(), galil::HostModelOverrides(config)));
  galil::GalilLink link(config, model);
  const double segment_s = link.control_period_s();

  const std::vector<double> baseline = SleepOnly(ticks, segment_s);

  plant::MotorCommand holding;
  if (const plant::RobotStatus s = link.Prepare(plant::StartPose{}, &holding); !s.ok) {
    std::fprintf(stderr, "cannot prepare: %s\n", s.message.c_str());
    return 1;
  }
  // The robot is let go at the first Write and drops onto its feet, motors holding.
  std::vector<double> periods;
  auto last = Clock::now();
  for (int k = 0; k < ticks; ++k) {
    if (const plant::RobotStatus s = link.Write(holding); !s.ok) {
      std::fprintf(stderr, "tick %d: %s\n", k, s.message.c_str());
      return 1;
    }
    const auto now = Clock::now();
    if (k > 0) periods.push_back(std::chrono::duration<double>(now - last).count());
    last = now;
  }
  const double robot_s = link.Read().t_s;
  link.MotorsOff();

  const Jitter l = Summarise(periods, segment_s);
  const Jitter b = Summarise(baseline, segment_s);
  std::printf("Host control tick on the Galil link, %d ticks of %.4f ms (SCHED_FIFO %s)\n\n", ticks,
              segment_s * 1e3, priority > 0 ? std::to_string(priority).c_str() : "off");
  std::printf("| loop | mean period (us) | p50 jitter (us) | p99 jitter (us) | worst (us) |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  std::printf("| sleep only (baseline) | %.1f | %.1f | %.1f | %.1f |\n", b.mean_period_us, b.p50_us,
              b.p99_us, b.worst_us);
  std::printf("| Galil link Write | %.1f | %.1f | %.1f | %.1f |\n", l.mean_period_us, l.p50_us,
              l.p99_us, l.worst_us);
  std::printf("\nlink p99 / baseline p99: %.2f; robot time %.3f s for %d ticks (%.4f ms each)\n",
              l.p99_us / std::max(b.p99_us, 1e-3), robot_s, ticks, robot_s / ticks * 1e3);
  return 0;
}
