// The hop's horizontal velocity from the flight's torso positions (Sec. 3.1: the mean from
// lift-off to TOF): the boom yaw encoder's readings, each tick's difference turned into a
// horizontal velocity (Eq. C.2) and summed into a position from lift-off.
#pragma once

namespace kurmet::control {

/// One flight's torso positions, tick by tick at a constant period, and the two estimates of
/// its horizontal velocity from them.
class FlightVelocity {
 public:
  /// Lift-off: the flight's first position, at time 0.
  void Start();
  /// One tick later: the horizontal velocity over that tick (its displacement over the period).
  void AddTick(double tick_velocity_m_s, double period_s);
  /// The mean of the ticks' velocities: (last position - first) / the flight's time at a
  /// constant period, the mean the thesis defines. One encoder count over the flight is its
  /// resolution.
  double EndpointMean() const;
  /// The least-squares slope of position over time: the same mean for a flight at constant
  /// horizontal acceleration, and every reading counts, so the count's quantisation averages
  /// out.
  double LeastSquaresSlope() const;

 private:
  int samples_ = 0;
  double t_s_ = 0, x_m_ = 0;
  double sum_velocity_m_s_ = 0;
  // Sums over the samples for the least-squares line.
  double sum_t_s_ = 0, sum_x_m_ = 0, sum_tt_s2_ = 0, sum_tx_m_s_ = 0;
};

}  // namespace kurmet::control
