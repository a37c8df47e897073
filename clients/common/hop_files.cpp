#include "clients/common/hop_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "clients/common/hop_plot.hpp"
#include "control/fuzzy/adaptation.hpp"
#include "control/hop_sequence.hpp"

namespace kurmet::clients {
namespace {

// The client reads the profile's shape only; the server checks its values against the
// rulebase it runs (the span of its h_o and v_o centres).
control::ProfileRange AnyRange() {
  control::ProfileRange range;
  range.min_height_m = -1e9;
  range.max_height_m = 1e9;
  range.min_velocity_m_s = -1e9;
  range.max_velocity_m_s = 1e9;
  range.max_hops = 1000000;
  return range;
}

}  // namespace

bool IsHopCommand(const SequenceCommand& command) {
  return dynamic_cast<const control::HopSpec*>(command.spec.get()) != nullptr;
}

void AddHopFileOptions(CLI::App& command, HopFiles& files) {
  command
      .add_option("--profile", files.profile_path,
                  "Hop profile (YAML: segments of hops, height_m, velocity_m_s; "
                  "configs/profiles/table-4-1.yaml)")
      ->required()
      ->type_name("FILE");
  command
      .add_option("--adaptation", files.adaptation_path,
                  "Adaptation to start from, read if it exists; with --adapt written back "
                  "after the run (the previous one kept as FILE.bak)")
      ->type_name("FILE");
  command
      .add_option("--plot", files.plot_path,
                  "Plot desired, reference and actual height and velocity per hop (PNG)")
      ->type_name("FILE.png");
}

std::optional<std::string> LoadHopFiles(const HopFiles& files, SequenceCommand& command) {
  auto& spec = dynamic_cast<control::HopSpec&>(*command.spec);
  try {
    spec.segments = control::LoadHopProfile(files.profile_path, AnyRange()).segments;
  } catch (const std::exception& e) {
    return std::string("--profile: ") + e.what();
  }
  if (!files.adaptation_path.empty() && std::filesystem::exists(files.adaptation_path)) {
    std::ifstream in(files.adaptation_path, std::ios::binary);
    std::ostringstream text;
    if (!in || !(text << in.rdbuf())) return "--adaptation: cannot read " + files.adaptation_path;
    try {
      control::fuzzy::ParseAdaptationJson(text.str(), files.adaptation_path);
    } catch (const std::exception& e) {
      return std::string("--adaptation: ") + e.what();
    }
    spec.adaptation_json = text.str();
  }
  return std::nullopt;
}

std::optional<std::string> SaveHopFiles(const HopFiles& files, const SequenceCommand& command,
                                        const v1::SequenceResult& result,
                                        std::vector<std::string>* notes) {
  const auto& spec = dynamic_cast<const control::HopSpec&>(*command.spec);
  if (spec.adapt && !files.adaptation_path.empty()) {
    if (result.hop().adaptation_json().empty()) {
      return "--adaptation: the run reported no adaptation; " + files.adaptation_path +
             " left unchanged";
    }
    try {
      control::fuzzy::WriteAdaptationFile(
          files.adaptation_path,
          control::fuzzy::ParseAdaptationJson(result.hop().adaptation_json(), "the result"));
    } catch (const std::exception& e) {
      return std::string("--adaptation: ") + e.what();
    }
    notes->push_back("adaptation written to " + files.adaptation_path);
  }
  if (!files.plot_path.empty()) {
    if (auto error = WriteHopPlot(files.plot_path, result.hop())) return error;
    notes->push_back("plot written to " + files.plot_path);
  }
  return std::nullopt;
}

}  // namespace kurmet::clients
