// A least-squares parabola through a flight's torso heights: the top of flight predicted
// from the quantised boom encoder before it happens, the ballistic fit the thesis proposes
// as future work (Sec. 6.2). The curvature is fitted too, not taken as g: the torso rides
// the boom, whose inertia about the pivot makes the torso's free-flight acceleration less
// than g.
#pragma once

namespace kurmet::control {

class BallisticApexFit {
 public:
  /// Starts a new flight at t0_s.
  void Reset(double t0_s);
  void Add(double t_s, double height_m);
  int samples() const { return n_; }
  /// The apex of the fitted parabola; false unless there are at least three samples and the
  /// fit curves downward.
  bool Apex(double* t_s, double* height_m) const;

 private:
  double t0_s_ = 0;
  int n_ = 0;
  double s1_ = 0, s2_ = 0, s3_ = 0, s4_ = 0;  // sums of tau^k
  double y0_ = 0, y1_ = 0, y2_ = 0;           // sums of tau^k y
};

}  // namespace kurmet::control
