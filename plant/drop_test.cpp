#include "plant/drop_test.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "plant/gearbox.hpp"
#include "plant/plant_simulator.hpp"
#include "plant/usea.hpp"

namespace kurmet::plant {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxDropDuration_s = 600.0;

std::string OutOfRange(const char* field, double value, double lo, double hi, const char* unit) {
  std::ostringstream s;
  s << field << ": " << value << " is outside the allowed range [" << lo << ", " << hi << "] "
    << unit;
  return s.str();
}

}  // namespace

HeldPose MakeHeldPose(const PlantModel& model, double torso_height_m, double thigh_rad,
                      double shank_rad) {
  const PlantParameters& p = model.parameters;
  HeldPose pose;
  StateVector& y = pose.state;
  y.setZero();
  y[kBoomElevation] =
      std::asin((torso_height_m - p.boom.pivot_height_m) / model.torso_centre_radius_m);
  for (int hip : {kRightHip, kLeftHip}) {
    y[hip] = thigh_rad;
    y[hip + 1] = shank_rad - thigh_rad;  // theta_k = theta_s - theta_h (Eq. 2.4)
  }
  // Gravity on the legs in this pose, with the boom held: Q_hip = tau_t + tau_s and
  // Q_knee = tau_s (Eq. 2.1-2.2) must balance it.
  const Vector6d gravity = CalcBiasForces(model, y);  // rates are zero: the gravity load
  std::array<double, kNumActuators> link_torque{};
  link_torque[kRightShank] = gravity[kRightKnee];
  link_torque[kRightThigh] = gravity[kRightHip] - gravity[kRightKnee];
  link_torque[kLeftShank] = gravity[kLeftKnee];
  link_torque[kLeftThigh] = gravity[kLeftHip] - gravity[kLeftKnee];
  std::array<double, kNumActuators> link_angle{}, link_rate{};
  LinkAngles(y, link_angle, link_rate);
  for (int a = 0; a < kNumActuators; ++a) {
    const double extension = StaticUseaExtension(p.usea, kUseaDirection[a], link_torque[a]);
    const double motor = p.gearbox.ratio * (link_angle[a] + kUseaDirection[a] * extension);
    MotorAngle(y, a) = motor;
    // The PD holds the load with a steady error: current = gearbox torque / k_t.
    const double current =
        GearboxInputTorque(p.gearbox, link_torque[a], 0.0) / p.motor.torque_constant_nm_a;
    pose.motor_setpoints_rad[a] = motor + current / p.position_loop.proportional_gain_a_rad;
  }
  return pose;
}

std::vector<std::string> CheckDropSettings(const PlantModel& model, const DropSettings& s) {
  const auto& lim = model.parameters.joint_limits;
  std::vector<std::string> problems;
  const double hip_deg = lim.hip_max_rad / kDegToRad;
  if (!(std::abs(s.thigh_deg) <= hip_deg)) {
    problems.push_back(OutOfRange("thigh_deg", s.thigh_deg, -hip_deg, hip_deg, "deg"));
  }
  const double knee_min = s.thigh_deg + lim.knee_min_rad / kDegToRad;
  const double knee_max = s.thigh_deg + lim.knee_max_rad / kDegToRad;
  if (std::isfinite(s.thigh_deg) && !(s.shank_deg >= knee_min && s.shank_deg <= knee_max)) {
    problems.push_back(OutOfRange("shank_deg", s.shank_deg, knee_min, knee_max,
                                  "deg (knee joint limits for this thigh angle)"));
  }
  if (!(s.duration_s > 0.0 && s.duration_s <= kMaxDropDuration_s)) {
    problems.push_back(OutOfRange("duration_s", s.duration_s, 0.001, kMaxDropDuration_s, "s"));
  }
  const double pivot = model.parameters.boom.pivot_height_m;
  const double reach = model.torso_centre_radius_m;
  const double max_height = pivot + 0.9 * reach;
  if (!(s.torso_height_m >= 0.0 && s.torso_height_m <= max_height)) {
    problems.push_back(OutOfRange("torso_height_m", s.torso_height_m, 0.0, max_height, "m"));
  } else if (problems.empty()) {
    // The feet must start clear of the ground.
    const HeldPose pose =
        MakeHeldPose(model, s.torso_height_m, s.thigh_deg * kDegToRad, s.shank_deg * kDegToRad);
    Kinematics kin;
    CalcKinematics(model, pose.state, kin);
    double lowest = 1e9;
    for (int c = 0; c < model.num_contact_points; ++c)
      lowest = std::min(lowest, kin.p_W_point[c].z());
    if (lowest <= 0.0) {
      std::ostringstream m;
      m << "torso_height_m: " << s.torso_height_m << " m puts the feet " << -lowest
        << " m into the ground; allowed range (" << s.torso_height_m - lowest << ", " << max_height
        << "] m for these leg angles";
      problems.push_back(m.str());
    }
  }
  return problems;
}

DropResult RunDrop(std::shared_ptr<const PlantModel> model, const DropSettings& s,
                   const IntegratorSettings& integrator,
                   const std::function<void(const PlantSample&)>& on_sample) {
  const HeldPose pose =
      MakeHeldPose(*model, s.torso_height_m, s.thigh_deg * kDegToRad, s.shank_deg * kDegToRad);
  PlantSimulator sim(model, integrator, pose.state, InitialHybridState(*model));
  DropResult result;
  HopEventDetector detector;
  const long ticks = std::lround(s.duration_s / model->parameters.integration.control_period_s);
  for (long k = 0;; ++k) {
    const TorsoObservation o = ObserveTorso(sim);
    HopEvent event;
    if (detector.Update(o.t_s, o.torso_height_m, o.torso_vertical_velocity_m_s, o.feet_on_ground,
                        &event)) {
      result.events.push_back(event);
    }
    if (on_sample) on_sample(SamplePlant(sim));
    if (k == ticks) {
      result.settled_torso_height_m = o.torso_height_m;
      break;
    }
    result.status = sim.Tick(pose.motor_setpoints_rad);
    if (!result.status.ok()) break;
  }
  result.integrator_stats = sim.integrator_stats();
  return result;
}

}  // namespace kurmet::plant
