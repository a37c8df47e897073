// The fuzzy curves of thesis Figs. 4.1-4.4: the rulebase's outputs against v_o over its
// range, for each h_o centre (dh_d, dv_d at their middle centres: 0 for Table 3.3; Fig. 4.1)
// and for each dv_d centre (h_o and dh_d at their middle centres: 0.58 m and 0; Fig. 4.2),
// and the same as thigh / shank thrust angles by Eq. 3.1-3.2 (Figs. 4.3, 4.4).
#pragma once

#include <string>
#include <vector>

#include "clients/common/plot.hpp"
#include "control/fuzzy/rulebase.hpp"

namespace kurmet::ctl {

struct FuzzyCurves {
  std::vector<double> v_o_m_s;   // the samples, over the v_o centres' range
  std::vector<double> h_o_m;     // the parameters of Figs. 4.1 / 4.3
  std::vector<double> dv_d_m_s;  // of Figs. 4.2 / 4.4
  double middle_h_o_m = 0, middle_dh_d_m = 0, middle_dv_d_m_s = 0;            // the fixed inputs
  std::vector<std::vector<control::fuzzy::FuzzyOutputs>> by_height;           // [h_o][sample]
  std::vector<std::vector<control::fuzzy::FuzzyOutputs>> by_velocity_change;  // [dv_d][sample]
};

FuzzyCurves ComputeFuzzyCurves(const control::fuzzy::Rulebase& rulebase, int samples = 241);

/// Two gnuplot data sets (index 0: by h_o, index 1: by dv_d), one row per v_o sample: v_o,
/// then for each curve comm, diff, thigh, shank (motor-side rad), with a header comment.
std::string FuzzyCurvesTable(const FuzzyCurves& curves);

/// Four panels (Figs. 4.1-4.4) of the table above, stored as "curves.dat"; title names the
/// rulebase.
clients::GnuplotPlot FuzzyCurvesPlot(const FuzzyCurves& curves, const std::string& title);

}  // namespace kurmet::ctl
