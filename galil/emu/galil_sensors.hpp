// What the DMC-4040's own inputs read from the plant, by configs/galil.yaml's wiring (the
// same GalilConfig the link decodes with): motor encoders on the motor axes, the boom and
// torso encoders on the axes' auxiliary inputs, the joint potentiometers on the 12-bit
// ±10 V analog inputs, the foot switches on the digital inputs.
#pragma once

#include <array>
#include <cstdint>

#include "galil/data_record.hpp"
#include "galil/galil_config.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_state.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::galil::emu {

/// The analog and digital inputs the emulator has (@AN[1-8], @IN[1-8]: bank 0).
inline constexpr int kNumAnalogInputs = 8;
inline constexpr int kNumDigitalInputs = 8;
/// The DMC-4040's standard analog inputs: 12 bits over ±10 V at AQ 2 (galil.md §2.4, the
/// thesis' Sec. 2.2.2), so one step is 20 V / 4096.
inline constexpr int kAnalogInputBits = 12;
inline constexpr double kAnalogInputMax_v = 10.0;
inline constexpr double kAnalogInputStep_v = 2.0 * kAnalogInputMax_v / (1 << kAnalogInputBits);

struct GalilInputs {
  /// The motor encoders of axes A-D (motor side; an axis without a motor reads 0), before
  /// DP's offsets: round(motor angle * counts_per_rev / 2 pi).
  std::array<std::int64_t, kNumAxes> motor_counts{};
  /// The auxiliary encoders of axes A-D: round((angle - zero_rad) * counts_per_rev / 2 pi).
  std::array<std::int64_t, kNumAxes> aux_counts{};
  /// @AN[1-8] in volts, quantised to kAnalogInputStep_v within ±10 V.
  std::array<double, kNumAnalogInputs> analog_v{};
  /// @IN[1-8]: the foot switches with their polarity (unwired inputs read 0).
  std::array<bool, kNumDigitalInputs> digital{};
};

/// The inputs for the plant state y; plant_sensors: plant::EncodeSensors at y (its foot
/// contact switches). A non-finite angle reads 0.
GalilInputs ReadGalilInputs(const GalilConfig& config, const plant::PlantModel& model,
                            const plant::StateVector& y,
                            const plant::SensorReadings& plant_sensors);

/// volts on a ±10 V 12-bit input: the nearest step, within the input's range.
double QuantizeAnalogInput(double volts);

}  // namespace kurmet::galil::emu
