// One axis of the DMC-4040's servo (galil.md §2.3): the digital filter
//   D(z) = KP + KD (z - 1) / z + KI z / (2 (z - 1))
// on the position error in encoder counts, its output in volts (32767 filter units are
// 9.998 V, so KP 1 with an error of 1 count is 0.0003 V), limited by TL and TK; then the
// amplifier, which turns the command volts into motor current at its gain and folds back
// from its peak to its continuous current (plant/servo.hpp's I^2 t model, which
// PlantSimulator::TickWithCurrents bypasses).
//
// TL and TK, our reading of the DMC-40x0 reference (galil.md §2.3, UNVERIFIED on hardware):
// TL is the continuous limit and TK the peak one. With TK above TL the output may reach TK
// for kPeakTorqueDuration_s, tracked like the amplifier's I^2 t: heat' = v^2 - TL^2 (never
// below zero); the limit is TK while the heat is below (TK^2 - TL^2) kPeakTorqueDuration_s,
// TL after that until it cools. TK 0 (the default) or TK <= TL: TL alone.
#pragma once

#include <cstdint>

#include "galil/amplifier_gain.hpp"
#include "plant/plant_parameters.hpp"
#include "plant/servo.hpp"

namespace kurmet::galil::emu {

/// The filter's full-scale output: 32767 units are 9.998 V (galil.md §2.3).
inline constexpr double kFilterFullScale_v = 9.998;
inline constexpr double kFilterFullScaleUnits = 32767.0;
inline constexpr double kVoltsPerFilterUnit = kFilterFullScale_v / kFilterFullScaleUnits;
/// Choice (galil.md §2.3 gives no duration): how long the output may stay at TK.
inline constexpr double kPeakTorqueDuration_s = 1.0;
/// One axis' settings, in the controller's units. Defaults: the DMC-40x0's at power-up
/// (galil.md §2.3 table).
struct ServoGains {
  double kp = 6.0;
  double kd = 64.0;
  double ki = 0.0;
  double integrator_limit_v = 9.998;  // IL
  double torque_limit_v = 9.998;      // TL
  double peak_torque_limit_v = 0.0;   // TK (0: off)
};

struct AxisServoState {
  std::int64_t previous_error_counts = 0;
  double error_sum_counts = 0;  // the integrator's sum of errors
  double peak_heat_v2s = 0;     // TK's I^2 t-like accumulator, volts^2 s
  plant::ServoState amplifier;  // the amplifier's heat (plant/servo.hpp)
};

/// The filter's output for this sample's error (counts), TL / TK applied; advances state
/// (previous error, integrator, TK's heat) over sample_s.
double FilterVolts(const ServoGains& gains, AxisServoState& state, std::int64_t error_counts,
                   double sample_s);

/// The motor current for a command in volts: volts times the amplifier's gain
/// (galil/amplifier_gain.hpp), limited to its peak or continuous current by its heat, which
/// advances over sample_s.
double AmplifierCurrent(const plant::AmplifierParameters& amplifier, plant::ServoState& state,
                        double command_v, double sample_s);

/// A motor turned off: the filter forgets its past (SH starts from a zero error) and the
/// amplifier cools as it does at zero current.
void ResetFilter(AxisServoState& state);

}  // namespace kurmet::galil::emu
