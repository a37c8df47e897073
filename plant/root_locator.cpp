#include "plant/root_locator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace kurmet::plant {
namespace {

/// Whether any guard changed sign: GuardCrossed without a branch per guard. The guards'
/// signs follow no pattern a branch predictor learns, and this check runs after every step.
bool AnyCrossing(const std::vector<double>& lo, const std::vector<double>& hi) {
  const std::size_t n = lo.size();
  const double* l = lo.data();
  const double* h = hi.data();
  long crossed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    crossed |= static_cast<long>((l[i] < 0.0) & (h[i] >= 0.0)) |
               static_cast<long>((l[i] > 0.0) & (h[i] <= 0.0));
  }
  return crossed != 0;
}

/// Among the guards that changed sign from lo to hi, the one whose secant crosses zero
/// earliest (largest fraction of the interval still to go); -1 if none changed sign.
int EarliestCrossing(const std::vector<double>& lo, const std::vector<double>& hi) {
  int best = -1;
  double best_fraction = -1.0;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    if (!GuardCrossed(lo[i], hi[i])) continue;
    const double fraction = std::abs(hi[i] / (hi[i] - lo[i]));
    if (fraction > best_fraction) {
      best_fraction = fraction;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

RootLocation LocateFirstRoot(double t_start, const std::vector<double>& g_start, double t_end,
                             const std::vector<double>& g_end, const GuardAtTime& guard_at_time,
                             double time_tolerance_s) {
  RootLocation r;
  r.t_s = t_end;
  if (!AnyCrossing(g_start, g_end)) return r;  // the common case: one pass, no allocation
  int lead = EarliestCrossing(g_start, g_end);

  double t_lo = t_start, t_hi = t_end;
  std::vector<double> g_lo = g_start, g_hi = g_end, g_mid(g_start.size());
  // Anderson-Bjorck: when the same end is kept twice in a row, scale its guard value by
  // m = 1 - g(new) / g(previous trial on the moving side) (or 1/2 if that is not positive),
  // so the secant stops creeping towards the root from one side. weight scales g_lo
  // relative to g_hi.
  int side = 0;
  double weight = 1.0;
  int weighted_lead = lead;
  while (t_hi - t_lo > time_tolerance_s) {
    if (lead != weighted_lead) {
      weight = 1.0;  // another guard leads: its secant starts afresh
      weighted_lead = lead;
    }
    const double width = t_hi - t_lo;
    double t_mid = t_hi - width * g_hi[lead] / (g_hi[lead] - weight * g_lo[lead]);
    // Aim half a tolerance past the estimate, away from the end that just moved: once the
    // secant is that accurate, the trial lands on the far side of the root and the bracket
    // closes at once instead of creeping towards it from one side.
    const double margin = 0.5 * time_tolerance_s;
    if (side == 1) t_mid -= margin;
    if (side == 2) t_mid += margin;
    // Keep the trial point off the ends so the bracket always shrinks by a useful amount.
    if (!(t_mid - t_lo >= margin)) t_mid = t_lo + std::max(margin, 0.1 * width);
    if (!(t_hi - t_mid >= margin)) t_mid = t_hi - std::max(margin, 0.1 * width);
    guard_at_time(t_mid, g_mid.data());
    ++r.guard_evaluations;
    const int previous_side = side;
    const int lead_lo = EarliestCrossing(g_lo, g_mid);
    if (lead_lo >= 0) {
      // The root is in (t_lo, t_mid]: hi moves, lo is kept.
      const double ratio = g_mid[lead] / g_hi[lead];
      t_hi = t_mid;
      g_hi.swap(g_mid);
      side = 1;
      if (lead_lo != lead) {
        lead = lead_lo;
      } else if (previous_side == 1) {
        const double m = 1.0 - ratio;
        weight *= m > 0.0 ? m : 0.5;
      } else {
        weight = 1.0;
      }
    } else {
      const double ratio = g_mid[lead] / g_lo[lead];
      t_lo = t_mid;
      g_lo.swap(g_mid);
      side = 2;
      const int lead_hi = EarliestCrossing(g_lo, g_hi);
      if (lead_hi != lead) {
        lead = lead_hi;
      } else if (previous_side == 2) {
        const double m = 1.0 - ratio;
        weight /= m > 0.0 ? m : 0.5;
      } else {
        weight = 1.0;
      }
    }
  }

  r.found = true;
  r.t_s = t_hi;
  r.g = g_hi;
  r.direction.assign(g_hi.size(), 0);
  for (std::size_t i = 0; i < g_hi.size(); ++i) {
    if (GuardCrossed(g_lo[i], g_hi[i])) r.direction[i] = g_lo[i] > 0.0 ? -1 : +1;
  }
  return r;
}

}  // namespace kurmet::plant
