// The fuzzification interface of the fuzzy controller (thesis Sec. 3.4, Table 3.3): the four
// inputs, their membership-function centres and the certainties of the functions at a value.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace kurmet::control::fuzzy {

/// h_o, v_o, dh_d, dv_d in this order (the order of the digits of a rule index).
inline constexpr int kNumInputs = 4;
/// One digit per input in a rule index: at most 9 membership functions per input.
inline constexpr int kMaxCentres = 9;

/// The controller inputs at a TOF (Sec. 3.3), SI.
struct FuzzyInputs {
  double height_m = 0;            // h_o: torso height at this TOF
  double velocity_m_s = 0;        // v_o: hop velocity of the hop that ends at this TOF
  double delta_height_m = 0;      // dh_d: desired height at the next TOF minus h_o
  double delta_velocity_m_s = 0;  // dv_d: desired velocity at the next TOF minus v_o
};

/// The inputs as an array in the order h_o, v_o, dh_d, dv_d.
std::array<double, kNumInputs> AsArray(const FuzzyInputs& inputs);
FuzzyInputs FromArray(const std::array<double, kNumInputs>& values);

/// The membership-function centres of each input (SI: m, m/s, m, m/s); Table 3.3 by default.
struct MembershipCentres {
  std::array<std::vector<double>, kNumInputs> centres = {{{0.54, 0.58, 0.62},
                                                          {-0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6},
                                                          {-0.02, 0.0, 0.02},
                                                          {-0.2, 0.0, 0.2}}};
  bool operator==(const MembershipCentres&) const = default;
};

/// "h_o", "v_o", "dh_d", "dv_d" (the names in the rulebase files and in FLL); "?" otherwise.
const char* InputName(int input);

/// Every problem, each naming the input and the centre: 2..9 centres per input, finite,
/// strictly increasing. The thesis spaces them equally; unequal spacing is allowed (the
/// triangles are then not symmetric, but they still reach zero at the neighbouring centres).
std::vector<std::string> CheckCentres(const MembershipCentres& centres);

/// The certainties of an input's membership functions at a value. The functions are
/// triangles with certainty 1 at their centre reaching zero at the neighbours' centres
/// (Fig. 3.10); the outermost ones saturate at 1 beyond the outermost centres. So at most
/// two functions are non-zero, lower and lower + 1 (0-based), and their certainties sum to 1.
struct Membership {
  int lower = 0;               // 0-based index of the lower active function
  double lower_certainty = 1;  // the upper one (lower + 1) has 1 - lower_certainty
};

/// Requires centres valid (CheckCentres). At or below the first centre: {0, 1}; at or above
/// the last: {n - 1, 1}; exactly at centre i: {i, 1}. NaN gives {0, NaN}.
Membership Fuzzify(const std::vector<double>& centres, double x);

}  // namespace kurmet::control::fuzzy
