// Training the fuzzy rulebase in process (Sec. 3.5, Table 3.4), for `kurmetctl rulebase
// train` and `kurmet-sim train`: on the nominal (or --plant) model with the default
// integrator, progress on stderr, the rulebase written atomically, then a report per rule
// (iterations, converged, final errors) with every unconverged rule listed.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "clients/common/plant_options.hpp"

namespace kurmet::clients {

struct TrainOptions {
  std::string out_path;
  int threads = 0;  // 0: every hardware thread
  bool json = false;
  // The hopping configuration trained for (a `tune hop` result); empty: the configs
  // directory's control/hopping.yaml.
  std::string hopping_path;
};

/// Adds --out (required), --threads, --hopping and (unless the program has a global one) --json.
void AddTrainOptions(CLI::App& command, TrainOptions& options, bool add_json);

/// Trains and reports; program ("kurmet-sim train") leads the messages. The exit code.
int RunTrain(const std::string& program, const TrainOptions& options, const PlantOptions& plant);

}  // namespace kurmet::clients
