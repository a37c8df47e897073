#include "control/ballistic_apex.hpp"

#include <cmath>

namespace kurmet::control {

void BallisticApexFit::Reset(double t0_s) {
  *this = BallisticApexFit{};
  t0_s_ = t0_s;
}

void BallisticApexFit::Add(double t_s, double y) {
  const double tau = t_s - t0_s_;
  const double tau2 = tau * tau;
  ++n_;
  s1_ += tau;
  s2_ += tau2;
  s3_ += tau2 * tau;
  s4_ += tau2 * tau2;
  y0_ += y;
  y1_ += tau * y;
  y2_ += tau2 * y;
}

bool BallisticApexFit::Apex(double* t_s, double* height_m) const {
  if (n_ < 3) return false;
  // Normal equations of y = a + b tau + c tau^2, solved by Cramer's rule.
  const double n = n_;
  const double m[3][3] = {{n, s1_, s2_}, {s1_, s2_, s3_}, {s2_, s3_, s4_}};
  const double r[3] = {y0_, y1_, y2_};
  const auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det3(m);
  if (!(std::abs(d) > 0)) return false;
  double coefficient[3];
  for (int k = 0; k < 3; ++k) {
    double mk[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) mk[i][j] = j == k ? r[i] : m[i][j];
    }
    coefficient[k] = det3(mk) / d;
  }
  const double a = coefficient[0], b = coefficient[1], c = coefficient[2];
  if (!(c < 0)) return false;
  const double tau = -b / (2 * c);
  *t_s = t0_s_ + tau;
  *height_m = a + b * tau + c * tau * tau;
  return true;
}

}  // namespace kurmet::control
