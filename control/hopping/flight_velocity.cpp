#include "control/hopping/flight_velocity.hpp"

namespace kurmet::control {

void FlightVelocity::Start() {
  *this = FlightVelocity{};
  samples_ = 1;  // (0, 0): every sum is still zero
}

void FlightVelocity::Add(double tick_velocity_m_s, double period_s) {
  t_s_ += period_s;
  x_m_ += tick_velocity_m_s * period_s;
  sum_velocity_m_s_ += tick_velocity_m_s;
  ++samples_;
  sum_t_ += t_s_;
  sum_x_ += x_m_;
  sum_tt_ += t_s_ * t_s_;
  sum_tx_ += t_s_ * x_m_;
}

// The mean of the ticks' velocities: the same as the displacement over the time, summed in
// the order that keeps it bit for bit what the state machine has always reported.
double FlightVelocity::EndpointMean() const {
  return samples_ > 1 ? sum_velocity_m_s_ / (samples_ - 1) : 0.0;
}

double FlightVelocity::LeastSquaresSlope() const {
  const double n = samples_;
  const double denominator = n * sum_tt_ - sum_t_ * sum_t_;
  if (samples_ < 3 || denominator <= 0) return EndpointMean();
  return (n * sum_tx_ - sum_t_ * sum_x_) / denominator;
}

}  // namespace kurmet::control
