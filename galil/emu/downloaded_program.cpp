#include "galil/emu/downloaded_program.hpp"

namespace kurmet::galil::emu {

bool DownloadedProgram::HasLabel(std::string_view label) const {
  if (label.size() < 2 || label[0] != '#') return false;
  for (std::string_view line : lines_) {
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
    if (line.substr(0, label.size()) != label) continue;
    const std::string_view rest = line.substr(label.size());
    if (rest.empty() || rest[0] == ';' || rest[0] == ' ') return true;
  }
  return false;
}

}  // namespace kurmet::galil::emu
