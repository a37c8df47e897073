#include "clients/common/hop_plot.hpp"

#include <iomanip>
#include <sstream>

#include "clients/common/plot.hpp"

namespace kurmet::clients {

std::optional<std::string> WriteHopPlot(const std::string& png_path, const v1::HopResult& result) {
  // One row per hop, plotted twice (height, velocity).
  std::ostringstream data;
  data << std::setprecision(8);
  for (const v1::HopRecord& h : result.hops()) {
    data << h.index() << ' ' << h.desired_height_m() << ' ' << h.reference_height_m() << ' '
         << h.height_m() << ' ' << h.desired_velocity_m_s() << ' ' << h.reference_velocity_m_s()
         << ' ' << h.velocity_m_s() << '\n';
  }
  GnuplotPlot plot;
  plot.data = {{"hops.dat", data.str()}};
  plot.width_px = 900;
  plot.height_px = 700;
  const std::string d = GnuplotQuoted("hops.dat");
  plot.script =
      "set multiplot layout 2,1\n"
      "set grid\n"
      "set key outside right top\n"
      "set xlabel 'hop'\n"
      "set ylabel 'TOF height (m)'\n"
      "plot " +
      d + " using 1:2 with steps lw 2 title 'desired', " + d +
      " using 1:3 with linespoints pt 6 title 'reference', " + d +
      " using 1:4 with linespoints pt 7 title 'actual'\n"
      "set ylabel 'TOF velocity (m/s)'\n"
      "plot " +
      d + " using 1:5 with steps lw 2 title 'desired', " + d +
      " using 1:6 with linespoints pt 6 title 'reference', " + d +
      " using 1:7 with linespoints pt 7 title 'actual'\n"
      "unset multiplot\n";
  return PlotPngForOption(plot, png_path);
}

}  // namespace kurmet::clients
