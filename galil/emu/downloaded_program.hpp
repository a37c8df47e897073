// The program text DL downloads (galil.md §1.2, §2.1): kept as lines, searched for labels.
// The emulator does not interpret DMC code; XQ runs only the programs it implements
// natively (contour_watchdog.hpp's #KWATCH).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace kurmet::galil::emu {

/// DL's end of download: a line that is a backslash.
inline constexpr std::string_view kDownloadEnd = "\\";

class DownloadedProgram {
 public:
  void Replace(std::vector<std::string> lines) { lines_ = std::move(lines); }
  /// Whether a line starts with the label ("#KWATCH"), followed by the end of the line, ';'
  /// or a space.
  bool HasLabel(std::string_view label) const;
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  std::vector<std::string> lines_;
};

}  // namespace kurmet::galil::emu
