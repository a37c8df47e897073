// PNG plots drawn by gnuplot (Debian gnuplot-nox): the data files and the script go into a
// fresh temporary directory, the `gnuplot` binary runs there, and the PNG it wrote is
// checked and moved into place. For kurmetctl's rulebase curves and the hop plots.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kurmet::clients {

/// A file written into the plot's temporary directory, where the script finds it by name.
struct GnuplotFile {
  std::string name;  // a plain file name, e.g. "curves.dat"
  std::string contents;
};

struct GnuplotPlot {
  std::vector<GnuplotFile> data;
  /// What to draw. The terminal (pngcairo, else png), the size, UTF-8 and the output are set
  /// before it; it runs in the temporary directory.
  std::string script;
  int width_px = 1600;
  int height_px = 1200;
};

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Draws plot into png_path. Throws PlotError if gnuplot is not on PATH (naming the package
/// that provides it), if it fails (with its messages; its files are then kept and named), or
/// if it wrote no PNG; png_path is then untouched.
void PlotPng(const GnuplotPlot& plot, const std::filesystem::path& png_path);

/// PlotPng for a command's --plot option: its error as "--plot: ..." or nullopt.
std::optional<std::string> PlotPngForOption(const GnuplotPlot& plot,
                                            const std::filesystem::path& png_path);

/// A gnuplot string literal of text (single quotes, '' for a quote).
std::string GnuplotQuoted(const std::string& text);

}  // namespace kurmet::clients
