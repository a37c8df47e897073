#include "tuner/problem.hpp"

#include <algorithm>
#include <limits>

namespace kurmet::tuner {

double Violation(const Evaluation& e) {
  if (!e.ok) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (double c : e.constraints) worst = std::max(worst, c);
  return worst;
}

}  // namespace kurmet::tuner
