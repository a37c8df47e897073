// A logged drop (Sec. 2.5.2) as the calibration reads it: the CSV `kurmetctl drop --csv` and
// `kurmet-sim drop --csv` write (plant::WriteCsvHeader's columns, one row per tick from the
// release at t = 0), or one recorded on the robot with the same column names. Only the
// sensor columns are read (the boom's elevation encoder, the four joint potentiometers, the
// four motor encoders); the others may be absent or anything.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "control/drop.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"
#include "plant/plant_sample.hpp"

namespace kurmet::tuner {

inline constexpr std::size_t kDropLogChannels = 9;
/// The columns read, in this order.
const std::array<const char*, kDropLogChannels>& DropLogColumns();

struct DropLog {
  std::vector<double> t_s;  // from 0, increasing
  std::vector<std::array<double, kDropLogChannels>> values;
};

inline constexpr std::size_t kMaxDropLogRows = 120000;  // two minutes at 1 kHz
inline constexpr std::size_t kMinDropLogRows = 10;

/// Throws std::invalid_argument naming the source (unless empty), the line and the column: a
/// missing column, a value that is not a finite number, a time that does not increase or does not
/// start at 0 (within a tick), fewer than kMinDropLogRows or more than kMaxDropLogRows rows.
DropLog ParseDropLog(const std::string& csv, const std::string& source);

/// The channels of a sample, in DropLogColumns' order.
std::array<double, kDropLogChannels> DropLogChannels(const plant::PlantSample& sample);

/// Each channel's sensor resolution on this plant (rad): the boom and motor encoders' count,
/// the potentiometers' ADC step. The calibration weighs each channel's residuals by it.
std::array<double, kDropLogChannels> DropLogResolution(const plant::PlantModel& model);

/// A synthetic log: the drop simulated on the model, written as `kurmet-sim drop --csv`
/// writes it, with Gaussian noise of noise_in_resolutions x DropLogResolution on each sensor
/// column (seeded: the same seed, the same log).
std::string SimulateDropLog(std::shared_ptr<const plant::PlantModel> model,
                            const plant::IntegratorSettings& integrator,
                            const control::DropSpec& drop, double noise_in_resolutions,
                            std::uint64_t seed);

}  // namespace kurmet::tuner
