#include "tuner/drop_log.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "control/simulated_run.hpp"

namespace kurmet::tuner {
namespace {

constexpr char kTimeColumn[] = "t_s";

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// "source: " before a message, nothing for an unnamed source.
std::string Prefix(const std::string& source) {
  return source.empty() ? "" : source + ": ";
}

std::string Shown(const std::string& text) {
  return text.size() <= 40 ? "'" + text + "'" : "'" + text.substr(0, 40) + "...'";
}

}  // namespace

const std::array<const char*, kDropLogChannels>& DropLogColumns() {
  static const std::array<const char*, kDropLogChannels> columns = {
      "boom_elevation_rad",    "right_hip_rad",        "right_knee_rad",
      "left_hip_rad",          "left_knee_rad",        "right_thigh_motor_rad",
      "right_shank_motor_rad", "left_thigh_motor_rad", "left_shank_motor_rad"};
  return columns;
}

DropLog ParseDropLog(const std::string& csv, const std::string& source) {
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(Prefix(source) + "the log is empty");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte order mark
  const std::vector<std::string> header = SplitCsvLine(line);
  auto column = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw std::invalid_argument(Prefix(source) + "line 1: no column '" + name +
                                "' (a drop log has the columns of kurmet-sim drop --csv)");
  };
  const std::size_t time = column(kTimeColumn);
  std::array<std::size_t, kDropLogChannels> channel{};
  for (std::size_t c = 0; c < kDropLogChannels; ++c) channel[c] = column(DropLogColumns()[c]);

  DropLog log;
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    if (log.t_s.size() == kMaxDropLogRows) {
      throw std::invalid_argument(Prefix(source) + "more than " + std::to_string(kMaxDropLogRows) +
                                  " rows (the allowed range is " + std::to_string(kMinDropLogRows) +
                                  " to " + std::to_string(kMaxDropLogRows) + ")");
    }
    const std::vector<std::string> cells = SplitCsvLine(line);
    auto number = [&](std::size_t index, const char* name) {
      const std::string where =
          Prefix(source) + "line " + std::to_string(line_number) + ", column '" + name + "': ";
      if (index >= cells.size()) throw std::invalid_argument(where + "missing");
      const std::string& text = cells[index];
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size()) {
        throw std::invalid_argument(where + Shown(text) + " is not a number");
      }
      if (!std::isfinite(v)) {
        throw std::invalid_argument(where + Shown(text) + " is not a finite number");
      }
      return v;
    };
    const double t = number(time, kTimeColumn);
    const std::string where =
        Prefix(source) + "line " + std::to_string(line_number) + ", column 't_s': ";
    if (log.t_s.empty() && std::abs(t) > 1e-3) {
      throw std::invalid_argument(where + std::to_string(t) +
                                  " s: the log starts at the release, t = 0 (within 1 ms)");
    }
    if (!log.t_s.empty() && !(t > log.t_s.back())) {
      throw std::invalid_argument(where + std::to_string(t) + " s does not come after " +
                                  std::to_string(log.t_s.back()) + " s");
    }
    std::array<double, kDropLogChannels> values{};
    for (std::size_t c = 0; c < kDropLogChannels; ++c)
      values[c] = number(channel[c], DropLogColumns()[c]);
    log.t_s.push_back(t);
    log.values.push_back(values);
  }
  if (log.t_s.size() < kMinDropLogRows) {
    throw std::invalid_argument(Prefix(source) + std::to_string(log.t_s.size()) +
                                " rows; a drop log needs at least " +
                                std::to_string(kMinDropLogRows));
  }
  return log;
}

std::array<double, kDropLogChannels> DropLogChannels(const plant::PlantSample& s) {
  return {s.boom_elevation_rad, s.joint_angle_rad[0], s.joint_angle_rad[1],
          s.joint_angle_rad[2], s.joint_angle_rad[3], s.motor_angle_rad[0],
          s.motor_angle_rad[1], s.motor_angle_rad[2], s.motor_angle_rad[3]};
}

std::array<double, kDropLogChannels> DropLogResolution(const plant::PlantModel& model) {
  const plant::SensorParameters& s = model.parameters.sensors;
  const double turn = 2 * std::numbers::pi;
  const double boom = turn / s.boom_encoder_counts_per_rev;
  const double potentiometer =
      (s.adc_max_v - s.adc_min_v) / std::ldexp(1.0, s.adc_bits) / s.potentiometer_v_per_rad;
  const double motor = turn / s.motor_encoder_counts_per_rev;
  return {boom,  potentiometer, potentiometer, potentiometer, potentiometer,
          motor, motor,         motor,         motor};
}

std::string SimulateDropLog(std::shared_ptr<const plant::PlantModel> model,
                            const plant::IntegratorSettings& integrator,
                            const control::DropSpec& drop, double noise_in_resolutions,
                            std::uint64_t seed) {
  const std::array<double, kDropLogChannels> resolution = DropLogResolution(*model);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::ostringstream out;
  out.precision(17);
  plant::WriteCsvHeader(out);
  const std::unique_ptr<control::SequenceController> controller = drop.MakeController();
  const control::SimulatedRun run = control::RunOnSimulatedRobot(
      model, integrator, *controller, [&](const plant::PlantSample& truth) {
        plant::PlantSample s = truth;
        std::array<double, kDropLogChannels> noise{};
        for (std::size_t c = 0; c < kDropLogChannels; ++c)
          noise[c] = noise_in_resolutions * resolution[c] * normal(random);
        s.boom_elevation_rad += noise[0];
        for (std::size_t j = 0; j < 4; ++j) {
          s.joint_angle_rad[j] += noise[1 + j];
          s.motor_angle_rad[j] += noise[5 + j];
        }
        plant::WriteCsvRow(out, s);
      });
  if (run.run.end != control::RunResult::End::kCompleted) {
    throw std::runtime_error(std::string("the simulated drop did not complete: ") +
                             control::RunEndName(run.run.end) + ": " + run.run.message);
  }
  return out.str();
}

}  // namespace kurmet::tuner
