#include "tuner/pareto_front.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kurmet::tuner {

bool IsObjectiveName(const std::string& objective) {
  const std::string metric = ObjectiveMetric(objective);
  if (metric.empty() || metric.size() > kMaxMetricName) return false;
  return std::all_of(metric.begin(), metric.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.';
  });
}

std::string ObjectiveMetric(const std::string& objective) {
  return !objective.empty() && objective.front() == '-' ? objective.substr(1) : objective;
}

bool ObjectiveVector(const Evaluation& e, const std::vector<std::string>& extra_objectives,
                     std::vector<double>* values, std::string* why) {
  const auto fail = [&](std::string reason) {
    if (why) *why = std::move(reason);
    return false;
  };
  values->clear();
  if (!e.ok) return fail("the evaluation failed");
  if (!std::isfinite(e.objective)) return fail("the objective is not a finite number");
  values->push_back(e.objective);
  for (const std::string& objective : extra_objectives) {
    const std::string metric = ObjectiveMetric(objective);
    const double* found = FindMetric(e, metric);
    if (found == nullptr) {
      return fail("the problem did not report the metric " + metric + " (an objective)");
    }
    if (!std::isfinite(*found)) {
      return fail("the metric " + metric + " (an objective) is not a finite number");
    }
    values->push_back(metric.size() < objective.size() ? -*found : *found);
  }
  return true;
}

bool Dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    better = better || a[k] < b[k];
  }
  return better;
}

std::vector<int> ParetoFront(const std::vector<EvaluationRecord>& history,
                             const std::vector<std::string>& extra_objectives) {
  // The candidates: feasible evaluations with every objective.
  std::vector<std::vector<double>> values;
  std::vector<int> indices;
  for (const EvaluationRecord& r : history) {
    std::vector<double> v;
    if (Violation(r.evaluation) > 0.0 || !ObjectiveVector(r.evaluation, extra_objectives, &v)) {
      continue;
    }
    values.push_back(std::move(v));
    indices.push_back(r.index);
  }
  // In lexicographic order of the objectives (then the index) whatever dominates a candidate
  // comes before it, and whatever dominates it is dominated by a member of the front found
  // so far, or is one: each candidate need only be compared with that front. An equal one
  // before it (the earlier) leaves it out too.
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (values[a] != values[b]) return values[a] < values[b];
    return indices[a] < indices[b];
  });
  std::vector<std::size_t> front;
  for (const std::size_t c : order) {
    const bool covered = std::any_of(front.begin(), front.end(), [&](std::size_t f) {
      return values[f] == values[c] || Dominates(values[f], values[c]);
    });
    if (!covered) front.push_back(c);
  }
  std::vector<int> result;
  result.reserve(front.size());
  for (const std::size_t f : front) result.push_back(indices[f]);
  return result;
}

}  // namespace kurmet::tuner
