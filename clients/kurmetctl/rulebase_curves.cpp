#include "clients/kurmetctl/rulebase_curves.hpp"

#include <cstdio>

namespace kurmet::ctl {

using control::fuzzy::FuzzyInputs;
using control::fuzzy::FuzzyOutputs;
using control::fuzzy::Infer;

FuzzyCurves ComputeFuzzyCurves(const control::fuzzy::Rulebase& rulebase, int samples) {
  const auto& c = rulebase.centres().centres;
  FuzzyCurves curves;
  curves.h_o_m = c[0];
  curves.dv_d_m_s = c[3];
  const FuzzyInputs middle = rulebase.RuleCentre(rulebase.CentreRule());
  curves.middle_h_o_m = middle.height_m;
  curves.middle_dh_d_m = middle.delta_height_m;
  curves.middle_dv_d_m_s = middle.delta_velocity_m_s;
  const double v_low = c[1].front(), v_high = c[1].back();
  for (int k = 0; k < samples; ++k) {
    curves.v_o_m_s.push_back(v_low + (v_high - v_low) * k / (samples - 1));
  }
  for (const double h : curves.h_o_m) {
    auto& curve = curves.by_height.emplace_back();
    for (const double v : curves.v_o_m_s) {
      curve.push_back(
          Infer(rulebase, {h, v, middle.delta_height_m, middle.delta_velocity_m_s}).outputs);
    }
  }
  for (const double dv : curves.dv_d_m_s) {
    auto& curve = curves.by_velocity_change.emplace_back();
    for (const double v : curves.v_o_m_s) {
      curve.push_back(Infer(rulebase, {middle.height_m, v, middle.delta_height_m, dv}).outputs);
    }
  }
  return curves;
}

namespace {

std::string Format(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

void AppendSet(std::string& t, const std::vector<double>& v,
               const std::vector<std::vector<FuzzyOutputs>>& curves) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    t += Format("%.17g", v[k]);
    for (const auto& curve : curves) {
      const auto thrust = control::fuzzy::ToThrustAngles(curve[k]);
      for (const double x : {curve[k].thrust_comm_motor_rad, curve[k].thrust_diff_motor_rad,
                             thrust.thigh_motor_rad, thrust.shank_motor_rad}) {
        t += ' ';
        t += Format("%.17g", x);
      }
    }
    t += "\n";
  }
}

// A panel: one curve per parameter value, two quantities each (solid, dashed).
std::string Panel(const std::string& title, int set, const std::string& parameter,
                  const std::string& unit, const std::vector<double>& values, bool thrust_angles) {
  std::string s = "set title " + clients::GnuplotQuoted(title) + "\n";
  s += "set xlabel 'v_o (m/s)'\n";
  if (thrust_angles) {
    s += "set ylabel 'θ_{thr,t} (solid), θ_{thr,s} (dashed) (rad, motor side)'\n";
    s += "unset y2label\nunset y2tics\nset ytics mirror\n";
  } else {
    s += "set ylabel 'θ_{thr,comm} (solid) (rad, motor side)'\n";
    s += "set y2label 'θ_{thr,diff} (dashed) (rad, motor side)'\n";
    s += "set ytics nomirror\nset y2tics\n";
  }
  s += "plot ";
  for (std::size_t j = 0; j < values.size(); ++j) {
    const std::string label = parameter + " = " + Format("%g", values[j]) + " " + unit;
    const std::size_t first = 2 + 4 * j + (thrust_angles ? 2 : 0);
    const std::string colour = " lc " + std::to_string(j + 1);
    s += std::string(j ? ", \\\n     " : "") + "'curves.dat' index " + std::to_string(set) +
         " using 1:" + std::to_string(first) + " with lines lw 2" + colour + " title " +
         clients::GnuplotQuoted(label) + ", \\\n     'curves.dat' index " + std::to_string(set) +
         " using 1:" + std::to_string(first + 1) + (thrust_angles ? "" : " axes x1y2") +
         " with lines lw 2 dt 2" + colour + " notitle";
  }
  return s + "\n";
}

}  // namespace

std::string FuzzyCurvesTable(const FuzzyCurves& c) {
  std::string t = "# kurmet fuzzy curves (thesis Figs. 4.1-4.4); motor-side rad\n";
  t += "# set 0: by h_o (dh_d = " + Format("%g", c.middle_dh_d_m) +
       " m, dv_d = " + Format("%g", c.middle_dv_d_m_s) + " m/s), h_o =";
  for (const double h : c.h_o_m) t += Format(" %g", h);
  t += " m\n# set 1: by dv_d (h_o = " + Format("%g", c.middle_h_o_m) +
       " m, dh_d = " + Format("%g", c.middle_dh_d_m) + " m), dv_d =";
  for (const double dv : c.dv_d_m_s) t += Format(" %g", dv);
  t += " m/s\n# columns: v_o_m_s, then per curve: comm diff thigh shank\n";
  AppendSet(t, c.v_o_m_s, c.by_height);
  t += "\n\n";  // the next gnuplot data set
  AppendSet(t, c.v_o_m_s, c.by_velocity_change);
  return t;
}

clients::GnuplotPlot FuzzyCurvesPlot(const FuzzyCurves& c, const std::string& title) {
  clients::GnuplotPlot plot;
  plot.data.push_back({"curves.dat", FuzzyCurvesTable(c)});
  const std::string by_height = "Δh_d = " + Format("%g", c.middle_dh_d_m) +
                                " m, Δv_d = " + Format("%g", c.middle_dv_d_m_s) + " m/s";
  const std::string by_velocity = "h_o = " + Format("%g", c.middle_h_o_m) +
                                  " m, Δh_d = " + Format("%g", c.middle_dh_d_m) + " m";
  plot.script =
      "set multiplot layout 2,2 title " + clients::GnuplotQuoted(title) +
      " noenhanced font ',13'\n"
      "set grid\nset key top center font ',9' samplen 2\n" +
      Panel("Fig. 4.1: θ_{thr,comm}, θ_{thr,diff} by h_o; " + by_height, 0, "h_o", "m", c.h_o_m,
            false) +
      Panel("Fig. 4.2: θ_{thr,comm}, θ_{thr,diff} by Δv_d; " + by_velocity, 1, "Δv_d", "m/s",
            c.dv_d_m_s, false) +
      Panel("Fig. 4.3: θ_{thr,t}, θ_{thr,s} by h_o; " + by_height, 0, "h_o", "m", c.h_o_m, true) +
      Panel("Fig. 4.4: θ_{thr,t}, θ_{thr,s} by Δv_d; " + by_velocity, 1, "Δv_d", "m/s", c.dv_d_m_s,
            true) +
      "unset multiplot\n";
  return plot;
}

}  // namespace kurmet::ctl
