// `kurmetctl tune jump`: jump tuning (tuner/jump_tuning.hpp) in process on the --plant model,
// with one of the optimiser's NLopt algorithms: progress on stderr, then the baseline
// (Table 5.1, or --params) against the best found, each constraint, and the best as a jump
// parameter file (--out, written atomically, only when it satisfies every constraint) that
// `jump --params` runs as it is. The tuner's jobs (a service, persistence, workers) come
// later; this is the same problem and optimiser they will run.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "clients/common/plant_options.hpp"

namespace kurmet::clients {

struct TuneJumpOptions {
  std::string algorithm = "cobyla";
  int max_evaluations = 300;
  double max_seconds = 0;
  std::uint64_t seed = 1;
  std::string params_path;  // the baseline; empty: configs/jump/table-5-1.yaml
  std::string out_path;
  bool json = false;
};

void AddTuneJumpOptions(CLI::App& command, TuneJumpOptions& options);

/// Tunes and reports; program ("kurmetctl tune jump") leads the messages. The exit code: 0
/// with a safe jump written, 1 when none satisfied every constraint, 2 for bad input.
int RunTuneJump(const std::string& program, const TuneJumpOptions& options,
                const PlantOptions& plant);

}  // namespace kurmet::clients
