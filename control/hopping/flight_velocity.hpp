// The hop's horizontal velocity from the flight's torso positions (Sec. 3.1: the mean from
// lift-off to TOF): the boom yaw encoder's readings, each tick's difference turned into a
// horizontal displacement (Eq. C.2), summed into a position from lift-off.
#pragma once

namespace kurmet::control {

class FlightVelocity {
 public:
  /// Lift-off: the flight's first position, at time 0.
  void Start();
  /// One tick later: the horizontal velocity over that tick (the displacement over the period).
  void Add(double tick_velocity_m_s, double period_s);
  /// (last position - first) / the flight's time: the mean velocity, as the thesis defines it.
  /// One encoder count over the flight is its resolution.
  double EndpointMean() const;
  /// The least-squares slope of position over time: the same mean for a flight at constant
  /// horizontal velocity, and every reading counts, so the count's quantisation averages out.
  double LeastSquaresSlope() const;

 private:
  int samples_ = 0;
  double t_s_ = 0, x_m_ = 0;
  double sum_velocity_m_s_ = 0;
  double sum_t_ = 0, sum_x_ = 0, sum_tt_ = 0, sum_tx_ = 0;
};

}  // namespace kurmet::control
