// galil-emu's command line:
//   galil-emu --listen HOST:PORT [--plant FILE] [--plant-set k=v]... [--galil FILE]
//             [--galil-set k=v]... [--speed X] [--rt-priority N] [--fragment-replies]
#pragma once

#include <string>
#include <vector>

#include "galil/emu/emulator_server.hpp"
#include "galil/result.hpp"

namespace kurmet::galil::emu {

/// Above kurmetd's control thread (50), so that the emulated controller runs first.
inline constexpr int kDefaultRealtimePriority = 60;

struct EmulatorOptions {
  ServerOptions server;
  std::string plant_file;  // empty: the shipped plant/kurmet.yaml
  std::vector<std::string> plant_overrides;
  std::string galil_file;  // empty: the shipped galil.yaml
  std::vector<std::string> galil_overrides;
  /// SCHED_FIFO priority of every thread (0: ordinary scheduling). A controller never
  /// lags its servo sample, so neither may its emulator when the host is loaded: a late
  /// sample thread bursts through the contour queue and trips the link's watchdog.
  int realtime_priority = kDefaultRealtimePriority;
  bool help = false;
};

/// The usage text --help prints.
extern const char kEmulatorUsage[];

/// The options of argv[1..]; a problem names the option and its allowed values.
Result<EmulatorOptions> ParseEmulatorOptions(const std::vector<std::string>& args);

}  // namespace kurmet::galil::emu
