// The plot of a jump sequence in the style of thesis Figs. 5.1-5.5, drawn by gnuplot into a
// PNG from the trajectory samples of the run (the rows `--csv` writes): the torso height with
// each hop's role at its TOF, the left thigh and shank link angles with their motors'
// positions, and the left motors' armature currents, over time. For kurmetctl and kurmet-sim
// alike: `jump --plot FILE.png`.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clients/common/sequence_options.hpp"
#include "kurmet/v1/robot_service.pb.h"
#include "plant/plant_sample.hpp"

namespace kurmet::clients {

/// Whether command is the jump kind's.
bool IsJumpCommand(const SequenceCommand& command);

/// Adds --plot to the jump command.
void AddJumpPlotOption(CLI::App& command, std::string& plot_path);

/// Writes the PNG at png_path from the run's samples and its result (its jump steps and TOF
/// events), and a line saying so into *notes; the error (no samples, gnuplot missing or
/// failing) or nullopt.
std::optional<std::string> SaveJumpPlot(const std::string& png_path,
                                        const std::vector<plant::PlantSample>& samples,
                                        const v1::SequenceResult& result,
                                        std::vector<std::string>* notes);

}  // namespace kurmet::clients
