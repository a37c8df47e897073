// The plot of a hop run in the style of thesis Figs. 4.5-4.9: the desired, reference and
// actual TOF height (top) and velocity (bottom) per hop, drawn by gnuplot into a PNG.
#pragma once

#include <optional>
#include <string>

#include "kurmet/v1/robot_service.pb.h"

namespace kurmet::clients {

/// Writes the PNG at png_path; the error (gnuplot missing or failing, the file not written)
/// or nullopt.
std::optional<std::string> WriteHopPlot(const std::string& png_path, const v1::HopResult& result);

}  // namespace kurmet::clients
