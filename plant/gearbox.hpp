// Planetary gearbox with direction-dependent efficiency (Eq. 2.14, 2.21).
//
// Eq. 2.21 switches between forward (eta_f, motor drives the load) and backward
// (1/eta_b, the load drives the motor) efficiency on the sign of motor rate x load torque.
// That switch is a jump in the motor's acceleration whenever the motor reverses under load,
// which integrators chatter on. We blend the two with a sigmoid of the motor rate over a band
// (efficiency_band_motor_rad_s, NOTES.md); outside a few bands the thesis' values hold
// exactly. The torque is continuous in the load torque either way (it is zero at zero load).
#pragma once

#include <cmath>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

/// Fraction of forward drive: 1 when the motor drives the load, 0 when the load drives it.
inline double ForwardDriveFraction(const GearboxParameters& g, double link_torque_nm,
                                   double motor_rate_rad_s) {
  const double sign = link_torque_nm >= 0.0 ? 1.0 : -1.0;
  // Algebraic sigmoid x / sqrt(1 + x^2): the shape of tanh at a fraction of its cost.
  const double x = sign * motor_rate_rad_s / g.efficiency_band_motor_rad_s;
  return 0.5 * (1.0 + x / std::sqrt(1.0 + x * x));
}

/// The load torque the motor feels at the gearbox input (motor side), tau_L / (eta n_m).
inline double GearboxInputTorque(const GearboxParameters& g, double link_torque_nm,
                                 double motor_rate_rad_s) {
  const double s = ForwardDriveFraction(g, link_torque_nm, motor_rate_rad_s);
  const double inverse_efficiency = s / g.forward_efficiency + (1.0 - s) * g.backward_efficiency;
  return link_torque_nm / g.ratio * inverse_efficiency;
}

}  // namespace kurmet::plant
