#include "clients/common/jump_plot.hpp"

#include <iomanip>
#include <sstream>

#include "clients/common/plot.hpp"
#include "control/jump_sequence.hpp"

namespace kurmet::clients {

bool IsJumpCommand(const SequenceCommand& command) {
  return dynamic_cast<const control::JumpSpec*>(command.spec.get()) != nullptr;
}

void AddJumpPlotOption(CLI::App& command, std::string& plot_path) {
  command
      .add_option("--plot", plot_path,
                  "Plot torso height, left thigh and shank link and motor angles and motor "
                  "currents over the run (PNG, as thesis Figs. 5.1-5.5)")
      ->type_name("FILE.png");
}

std::optional<std::string> SaveJumpPlot(const std::string& png_path,
                                        const std::vector<plant::PlantSample>& samples,
                                        const v1::SequenceResult& result,
                                        std::vector<std::string>* notes) {
  if (samples.empty()) return "--plot: the run sent no trajectory samples to plot";
  std::ostringstream data;
  data << std::setprecision(8);
  for (const plant::PlantSample& s : samples) {
    // The shank's link angle from the vertical: the thigh's plus the knee's (Sec. 2.2.1).
    data << s.t_s << ' ' << s.torso_height_m << ' ' << s.joint_angle_rad[2] << ' '
         << s.joint_angle_rad[2] + s.joint_angle_rad[3] << ' '
         << s.motor_angle_rad[plant::kLeftThigh] << ' ' << s.motor_angle_rad[plant::kLeftShank]
         << ' ' << s.armature_current_a[plant::kLeftThigh] << ' '
         << s.armature_current_a[plant::kLeftShank] << '\n';
  }
  // Each hop's TOF, labelled with its role: the TOF event of the step's height (a step
  // ends at a TOF event and takes its height).
  std::ostringstream tofs;
  tofs << std::setprecision(8);
  for (const v1::JumpStep& step : result.jump().steps()) {
    for (const v1::HopEvent& e : result.events()) {
      if (e.kind() == v1::HOP_EVENT_KIND_TOF && e.torso_height_m() == step.height_m()) {
        tofs << e.t_s() << ' ' << e.torso_height_m() << ' ' << step.role() << '\n';
        break;
      }
    }
  }
  GnuplotPlot plot;
  plot.width_px = 1000;
  plot.height_px = 1100;
  plot.data = {{"run.dat", data.str()}, {"tofs.dat", tofs.str()}};
  const std::string d = GnuplotQuoted("run.dat");
  plot.script =
      "set multiplot layout 4,1\n"
      "set grid\n"
      "set key outside right top\n"
      "set ylabel 'torso height (m)'\n"
      "plot " +
      d + " using 1:2 with lines lw 2 title 'torso', " + GnuplotQuoted("tofs.dat") +
      " using 1:2:3 with labels point pt 7 offset 0,1 title 'TOF'\n"
      "set ylabel 'thigh (rad)'\n"
      "set y2label 'thigh motor (rad, motor side)'\n"
      "set y2tics\n"
      "plot " +
      d + " using 1:3 with lines lw 2 title 'link', " + d +
      " using 1:5 axes x1y2 with lines title 'motor'\n"
      "set ylabel 'shank (rad, from vertical)'\n"
      "set y2label 'shank motor (rad, motor side)'\n"
      "plot " +
      d + " using 1:4 with lines lw 2 title 'link', " + d +
      " using 1:6 axes x1y2 with lines title 'motor'\n"
      "unset y2label\n"
      "unset y2tics\n"
      "set xlabel 't (s)'\n"
      "set ylabel 'armature current (A)'\n"
      "plot " +
      d + " using 1:7 with lines title 'thigh motor', " + d +
      " using 1:8 with lines title 'shank motor'\n"
      "unset multiplot\n";
  if (auto error = PlotPngForOption(plot, png_path)) return error;
  notes->push_back("plot written to " + png_path);
  return std::nullopt;
}

}  // namespace kurmet::clients
