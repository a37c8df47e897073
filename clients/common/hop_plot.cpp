#include "clients/common/hop_plot.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

namespace kurmet::clients {
namespace {

// gnuplot reads a quoted file name with single quotes; a quote inside is doubled.
std::string Quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::optional<std::string> WriteHopPlot(const std::string& png_path, const v1::HopResult& result) {
  namespace fs = std::filesystem;
  // The data beside the PNG, removed afterwards: gnuplot plots it twice (height, velocity).
  const fs::path data = fs::path(png_path).string() + ".dat";
  {
    std::ofstream out(data);
    if (!out) return "--plot: cannot write " + data.string();
    out << std::setprecision(8);
    for (const v1::HopRecord& h : result.hops()) {
      out << h.index() << ' ' << h.desired_height_m() << ' ' << h.reference_height_m() << ' '
          << h.height_m() << ' ' << h.desired_velocity_m_s() << ' ' << h.reference_velocity_m_s()
          << ' ' << h.velocity_m_s() << '\n';
    }
  }
  const std::string d = Quoted(data.string());
  const std::string script =
      "set terminal pngcairo size 900,700 font ',10'\n"
      "set output " +
      Quoted(png_path) +
      "\n"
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
  FILE* gnuplot = popen("gnuplot", "w");
  if (!gnuplot) return "--plot: cannot start gnuplot";
  std::fputs(script.c_str(), gnuplot);
  const int status = pclose(gnuplot);
  std::error_code ignored;
  fs::remove(data, ignored);
  if (status != 0) return "--plot: gnuplot failed (is gnuplot installed?)";
  if (!fs::exists(png_path)) return "--plot: gnuplot wrote no " + png_path;
  return std::nullopt;
}

}  // namespace kurmet::clients
