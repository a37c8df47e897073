// The files of the hop command, for kurmetctl and kurmet-sim alike: --profile (the YAML
// profile, into the spec's segments), --adaptation (read before the run if it exists, into
// adaptation_json; written back after an --adapt run, keeping FILE.bak, so that successive
// runs accumulate) and --plot (the per-hop plot, clients/common/hop_plot.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clients/common/sequence_options.hpp"
#include "kurmet/v1/robot_service.pb.h"

namespace kurmet::clients {

struct HopFiles {
  std::string profile_path;
  std::string adaptation_path;
  std::string plot_path;
};

/// Whether command is the hop kind's.
bool IsHopCommand(const SequenceCommand& command);

/// Adds --profile (required), --adaptation and --plot to the hop command.
void AddHopFileOptions(CLI::App& command, HopFiles& files);

/// Before the run: the profile into the spec's segments, the adaptation file (when it
/// exists) into adaptation_json. The error, naming the file, or nullopt: the run must not
/// start then.
std::optional<std::string> LoadHopFiles(const HopFiles& files, SequenceCommand& command);

/// After the run, also one that ended in a fall (result: what was reached): the adaptation
/// written back if --adapt and --adaptation, the plot drawn if --plot. A line per file
/// written into *notes; the first error, or nullopt.
std::optional<std::string> SaveHopFiles(const HopFiles& files, const SequenceCommand& command,
                                        const v1::SequenceResult& result,
                                        std::vector<std::string>* notes);

}  // namespace kurmet::clients
