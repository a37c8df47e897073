// A problem solved by hand: minimise (x - 2)^2 + (y - 1)^2 subject to x + y <= 2. The
// unconstrained minimum (2, 1) violates it; on the line x + y = 2 the gradient
// (2(x - 2), 2(y - 1)) is parallel to (1, 1) where x - 2 = y - 1: (1.5, 0.5), objective 0.5.
// Evaluations beyond x = 2.5 fail, as a diverging simulation would. It counts the
// evaluations it makes.
#pragma once

#include <atomic>
#include <vector>

#include "tuner/problem.hpp"

namespace kurmet::tuner::testing {

class HandSolved final : public Problem {
 public:
  explicit HandSolved(std::vector<double> start = {0, 0}) : start_(std::move(start)) {}
  std::vector<std::string> parameter_names() const override { return {"x", "y"}; }
  std::vector<double> lower() const override { return {-3, -3}; }
  std::vector<double> upper() const override { return {3, 3}; }
  std::vector<double> start() const override { return start_; }
  std::vector<std::string> constraint_names() const override { return {"x + y - 2"}; }
  Evaluation Evaluate(const std::vector<double>& v, std::uint64_t) const override {
    ++evaluated;
    Evaluation e;
    if (v[0] > 2.5) {
      e.failure = "diverged";
      return e;
    }
    e.ok = true;
    e.objective = (v[0] - 2) * (v[0] - 2) + (v[1] - 1) * (v[1] - 1);
    e.constraints = {v[0] + v[1] - 2};
    return e;
  }

  mutable std::atomic<int> evaluated{0};  // Evaluate calls so far

 private:
  std::vector<double> start_;
};

}  // namespace kurmet::tuner::testing
