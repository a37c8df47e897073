#include "control/host_estimator.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

namespace kurmet::control {
namespace {

constexpr int kMaxDebounceTicks = 100;

}  // namespace

std::vector<std::string> CheckEstimatorSettings(const EstimatorSettings& s,
                                                double control_period_s) {
  std::vector<std::string> problems;
  const double nyquist_hz = 0.5 / control_period_s;
  if (!(s.velocity_cutoff_hz > 0.0 && s.velocity_cutoff_hz < nyquist_hz)) {
    std::ostringstream m;
    m << "velocity_cutoff_hz: " << s.velocity_cutoff_hz << " is outside the allowed range (0, "
      << nyquist_hz << ") Hz";
    problems.push_back(m.str());
  }
  for (const auto& [name, ticks] :
       {std::pair{"touchdown_debounce_ticks", s.touchdown_debounce_ticks},
        std::pair{"liftoff_debounce_ticks", s.liftoff_debounce_ticks}}) {
    if (!(ticks >= 1 && ticks <= kMaxDebounceTicks)) {
      std::ostringstream m;
      m << name << ": " << ticks << " is outside the allowed range [1, " << kMaxDebounceTicks
        << "] ticks";
      problems.push_back(m.str());
    }
  }
  if (!(s.tof.fit_skip_s >= 0.0 && s.tof.fit_skip_s <= 0.2)) {
    std::ostringstream m;
    m << "tof.fit_skip_s: " << s.tof.fit_skip_s << " is outside the allowed range [0, 0.2] s";
    problems.push_back(m.str());
  }
  if (!(s.tof.min_fit_samples >= 3 && s.tof.min_fit_samples <= 1000)) {
    std::ostringstream m;
    m << "tof.min_fit_samples: " << s.tof.min_fit_samples
      << " is outside the allowed range [3, 1000]";
    problems.push_back(m.str());
  }
  return problems;
}

HostEstimator::HostEstimator(const plant::PlantModel& model, const EstimatorSettings& settings)
    : model_(model),
      settings_(settings),
      period_s_(model.parameters.integration.control_period_s),
      elevation_rate_filter_(settings.velocity_cutoff_hz, 1.0 / period_s_),
      yaw_rate_filter_(settings.velocity_cutoff_hz, 1.0 / period_s_),
      events_(settings.tof) {}

Observation HostEstimator::Update(const plant::SensorReadings& readings) {
  Observation o;
  o.t_s = readings.t_s;
  o.sensors = plant::DecodeSensors(model_, readings);
  const double elevation = o.sensors.boom_pitch_rad - 0.5 * std::numbers::pi;
  const double yaw = o.sensors.boom_yaw_rad;
  if (!started_) {
    // The robot starts at rest (a prepared pose): the filters too.
    elevation_rate_filter_.Reset(0.0);
    yaw_rate_filter_.Reset(0.0);
    previous_elevation_rad_ = elevation;
    previous_yaw_rad_ = yaw;
    contact_ = o.sensors.foot_contact;
    started_ = true;
  }
  const double elevation_rate =
      elevation_rate_filter_.Update((elevation - previous_elevation_rad_) / period_s_);
  const double yaw_rate = yaw_rate_filter_.Update((yaw - previous_yaw_rad_) / period_s_);
  previous_elevation_rad_ = elevation;
  previous_yaw_rad_ = yaw;

  TorsoEstimate& torso = o.torso;
  torso.height_m = o.sensors.torso_height_m;
  torso.vertical_velocity_m_s = model_.torso_centre_radius_m * std::cos(elevation) * elevation_rate;
  torso.horizontal_velocity_m_s = plant::TorsoHorizontalVelocity(model_, elevation, yaw_rate);
  for (int leg = 0; leg < plant::kNumLegs; ++leg) {
    const int needed =
        contact_[leg] ? settings_.liftoff_debounce_ticks : settings_.touchdown_debounce_ticks;
    if (o.sensors.foot_contact[leg] == contact_[leg]) {
      contact_disagreement_ticks_[leg] = 0;
    } else if (++contact_disagreement_ticks_[leg] >= needed) {
      contact_[leg] = o.sensors.foot_contact[leg];
      contact_disagreement_ticks_[leg] = 0;
    }
  }
  torso.foot_contact = contact_;
  torso.feet_on_ground = contact_[plant::kRightLeg] || contact_[plant::kLeftLeg];
  HopEvent event;
  if (events_.Update(o.t_s, torso.height_m, torso.vertical_velocity_m_s, torso.feet_on_ground,
                     &event)) {
    o.event = event;
  }
  return o;
}

}  // namespace kurmet::control
