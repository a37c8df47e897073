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

const double* FindMetric(const Evaluation& e, const std::string& name) {
  for (const auto& [n, v] : e.metrics) {
    if (n == name) return &v;
  }
  return nullptr;
}

double MetricValue(const Evaluation& e, const std::string& name) {
  const double* v = FindMetric(e, name);
  return v != nullptr ? *v : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace kurmet::tuner
