// Locating the first sign change of the hybrid system's guards inside one integration step.
//
// The integrators advance one step at a time; after each step the guards g(y) are evaluated
// at the new state and compared with their values at the step's start. If any changed sign,
// the root is located on the integrator's dense output by the Anderson-Bjorck variant of regula
// falsi (as SUNDIALS' own root finders do), to a time tolerance instead of SUNDIALS' fixed
// 100 ulp: the guards here are heights, gaps and force margins, and 1e-10 s puts a touching
// foot point within a nanometre of the ground at any speed this robot reaches.
#pragma once

#include <functional>
#include <vector>

namespace kurmet::plant {

/// g at time t (on the dense output); writes num_roots values.
using GuardAtTime = std::function<void(double t, double* g)>;

struct RootLocation {
  bool found = false;
  double t_s = 0;              // the first time at or just past the root, within tolerance
  std::vector<double> g;       // the guards at t_s (when found)
  std::vector<int> direction;  // per guard: -1 fell through zero, +1 rose, 0 unchanged
  int guard_evaluations = 0;   // evaluations of guard_at_time spent locating
};

/// True if guard i changed sign from g_start to g_end (a guard exactly zero at the start
/// is one whose root was just handled; it counts only when it leaves zero and returns).
inline bool GuardCrossed(double g_start, double g_end) {
  return (g_start < 0.0 && g_end >= 0.0) || (g_start > 0.0 && g_end <= 0.0);
}

/// Finds the earliest sign change in (t_start, t_end], given the guards at both ends.
/// Returns found = false (and t_end) if no guard changed sign.
RootLocation LocateFirstRoot(double t_start, const std::vector<double>& g_start, double t_end,
                             const std::vector<double>& g_end, const GuardAtTime& guard_at_time,
                             double time_tolerance_s);

}  // namespace kurmet::plant
