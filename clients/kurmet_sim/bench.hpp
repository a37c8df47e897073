// kurmet-sim bench: real-time factor and accuracy of each integrator configuration.
#pragma once

#include <CLI/CLI.hpp>

#include "clients/common/plant_options.hpp"

namespace kurmet::sim_cli {

struct BenchOptions {
  clients::PlantOptions plant;
  std::vector<std::string> integrators;
  std::vector<std::string> scenarios = {"drop", "hop"};
  double min_seconds = 1.0;
  bool json = false;
};

void AddBenchCommand(CLI::App& app, BenchOptions& options);
int RunBench(const BenchOptions& options);

}  // namespace kurmet::sim_cli
