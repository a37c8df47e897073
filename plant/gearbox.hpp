// Planetary gearbox with direction-dependent efficiency (Eq. 2.14, 2.21).
//
// Eq. 2.21 switches between forward (eta_f, motor drives the load) and backward
// (1/eta_b, the load drives the motor) efficiency on the sign of motor rate x load torque.
// That switch is a jump in the motor's acceleration whenever the motor reverses under load,
// which integrators chatter on. We blend the two with a sigmoid of the motor rate over a band
// (efficiency_band_motor_rad_s, NOTES.md) through a lossless gear at standstill; at ten
// bands from standstill the thesis' values hold to 0.5 %. The torque is continuous in the
// load torque either way (it is zero at zero load).
#pragma once

#include <cmath>

#include "plant/plant_parameters.hpp"

namespace kurmet::plant {

/// The gearbox parameters as the right-hand side uses them: reciprocals and gains computed
/// once per model, so that an evaluation divides only where it must.
struct GearboxConstants {
  double inverse_ratio = 0;       // 1 / n_m
  double inverse_band_s_rad = 0;  // 1 / efficiency band (motor side)
  double forward_gain = 0;        // 1 / eta_f - 1
  double backward_gain = 0;       // 1 - eta_b
};

inline GearboxConstants MakeGearboxConstants(const GearboxParameters& g) {
  return {1.0 / g.ratio, 1.0 / g.efficiency_band_motor_rad_s, 1.0 / g.forward_efficiency - 1.0,
          1.0 - g.backward_efficiency};
}

/// The ratio (gearbox input torque) / (ideal input torque tau_L / n_m): 1/eta_f when the
/// motor drives the load, eta_b when the load drives the motor (Eq. 2.21), blended through
/// exactly 1 (a lossless gear) at standstill, so that the gearbox never delivers more power
/// than it receives, not even inside the band. The blend uses the algebraic sigmoid
/// u = x / sqrt(1 + x^2) of x = sign(tau_L) * motor rate / band.
inline double GearboxTorqueRatio(const GearboxConstants& g, double link_torque_nm,
                                 double motor_rate_rad_s) {
  const double sign = link_torque_nm >= 0.0 ? 1.0 : -1.0;
  const double x = sign * motor_rate_rad_s * g.inverse_band_s_rad;
  const double u = x / std::sqrt(1.0 + x * x);
  return u >= 0.0 ? 1.0 + u * g.forward_gain : 1.0 + u * g.backward_gain;
}

/// The load torque the motor feels at the gearbox input (motor side), tau_L / (eta n_m).
inline double GearboxInputTorque(const GearboxConstants& g, double link_torque_nm,
                                 double motor_rate_rad_s) {
  return link_torque_nm * g.inverse_ratio * GearboxTorqueRatio(g, link_torque_nm, motor_rate_rad_s);
}

inline double GearboxTorqueRatio(const GearboxParameters& g, double link_torque_nm,
                                 double motor_rate_rad_s) {
  return GearboxTorqueRatio(MakeGearboxConstants(g), link_torque_nm, motor_rate_rad_s);
}
inline double GearboxInputTorque(const GearboxParameters& g, double link_torque_nm,
                                 double motor_rate_rad_s) {
  return GearboxInputTorque(MakeGearboxConstants(g), link_torque_nm, motor_rate_rad_s);
}

}  // namespace kurmet::plant
