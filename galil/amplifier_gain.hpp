// The amplifier's gain behind the Galil's motor command: the AZBDC20A8 gives its peak current
// at the command's full scale (±10 V input, galil.md §2.3, as configs/galil.yaml's servo
// comment assumes), so its gain is peak_current_a / 10 V, 2 A/V for the plant's 20 A. The
// link's current interlock and galil-emu's amplifier both read a command through it.
#pragma once

#include "plant/plant_parameters.hpp"

namespace kurmet::galil {

/// The amplifier command at which the amplifier gives its peak current.
inline constexpr double kAmplifierFullScaleCommand_v = 10.0;

/// Amperes per volt of the Galil's command.
inline double AmplifierGainAPerV(const plant::AmplifierParameters& amplifier) {
  return amplifier.peak_current_a / kAmplifierFullScaleCommand_v;
}

}  // namespace kurmet::galil
