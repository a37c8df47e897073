#include "control/fuzzy/membership.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace kurmet::control::fuzzy {

std::array<double, kNumInputs> AsArray(const FuzzyInputs& in) {
  return {in.height_m, in.velocity_m_s, in.delta_height_m, in.delta_velocity_m_s};
}

FuzzyInputs FromArray(const std::array<double, kNumInputs>& v) {
  return {v[0], v[1], v[2], v[3]};
}

const char* InputName(int input) {
  static constexpr const char* kNames[kNumInputs] = {"h_o", "v_o", "dh_d", "dv_d"};
  return input >= 0 && input < kNumInputs ? kNames[input] : "?";
}

std::vector<std::string> CheckCentres(const MembershipCentres& m) {
  std::vector<std::string> problems;
  for (int i = 0; i < kNumInputs; ++i) {
    const std::vector<double>& c = m.centres[i];
    const std::string name = InputName(i);
    if (c.size() < 2 || c.size() > static_cast<std::size_t>(kMaxCentres)) {
      problems.push_back(name + ": " + std::to_string(c.size()) +
                         " centres, need 2 to 9 (one digit per input in a rule index)");
    }
    for (std::size_t k = 0; k < c.size(); ++k) {
      std::ostringstream where;
      where.precision(17);
      where << name << ": centre " << k + 1 << " (" << c[k] << ")";
      if (!std::isfinite(c[k])) {
        problems.push_back(where.str() + " is not finite");
      } else if (k > 0 && std::isfinite(c[k - 1]) && !(c[k] > c[k - 1])) {
        std::ostringstream previous;
        previous.precision(17);
        previous << c[k - 1];
        problems.push_back(where.str() + " is not above centre " + std::to_string(k) + " (" +
                           previous.str() + "); centres must increase strictly");
      }
    }
  }
  return problems;
}

Membership Fuzzify(const std::vector<double>& c, double x) {
  if (std::isnan(x)) return {0, std::numeric_limits<double>::quiet_NaN()};
  const int n = static_cast<int>(c.size());
  if (x <= c[0]) return {0, 1.0};
  if (x >= c[n - 1]) return {n - 1, 1.0};
  int lower = 0;
  while (x >= c[lower + 1]) ++lower;  // stops below n - 1: x < c[n - 1]
  // Certainty of the lower triangle on its falling side; the upper one rises by the rest.
  return {lower, (c[lower + 1] - x) / (c[lower + 1] - c[lower])};
}

}  // namespace kurmet::control::fuzzy
