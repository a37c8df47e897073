#include "control/hopping/flight_velocity.hpp"

namespace kurmet::control {

void FlightVelocity::Start() {
  *this = FlightVelocity{};
  samples_ = 1;  // (0, 0): every sum is still zero
}

void FlightVelocity::AddTick(double tick_velocity_m_s, double period_s) {
  t_s_ += period_s;
  x_m_ += tick_velocity_m_s * period_s;
  sum_velocity_m_s_ += tick_velocity_m_s;
  ++samples_;
  sum_t_s_ += t_s_;
  sum_x_m_ += x_m_;
  sum_tt_s2_ += t_s_ * t_s_;
  sum_tx_m_s_ += t_s_ * x_m_;
}

double FlightVelocity::EndpointMean() const {
  return samples_ > 1 ? sum_velocity_m_s_ / (samples_ - 1) : 0.0;
}

double FlightVelocity::LeastSquaresSlope() const {
  const double n = samples_;
  const double denominator = n * sum_tt_s2_ - sum_t_s_ * sum_t_s_;
  if (samples_ < 2 || denominator <= 0) return EndpointMean();
  return (n * sum_tx_m_s_ - sum_t_s_ * sum_x_m_) / denominator;
}

}  // namespace kurmet::control
