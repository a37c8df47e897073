#include "control/drop.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "plant/held_pose.hpp"

namespace kurmet::control {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxDropDuration_s = 600.0;

}  // namespace

void CheckHeldPose(const plant::PlantModel& model, const plant::StartPose& pose,
                   const PoseFieldNames& names, std::vector<std::string>& problems) {
  const auto& lim = model.parameters.joint_limits;
  const double u = names.angle_unit_rad;
  const std::size_t before = problems.size();
  CheckRange(problems, names.thigh, pose.thigh_rad / u, lim.hip_min_rad / u, lim.hip_max_rad / u,
             names.angle_unit);
  if (std::isfinite(pose.thigh_rad)) {
    // theta_k = theta_s - theta_t (Eq. 2.4) within the knee limits.
    CheckRange(problems, names.shank, pose.shank_rad / u, (pose.thigh_rad + lim.knee_min_rad) / u,
               (pose.thigh_rad + lim.knee_max_rad) / u,
               std::string(names.angle_unit) + " (knee joint limits for this thigh angle)");
  }
  const double max_height = plant::MaxHeldTorsoHeight(model);
  CheckRange(problems, names.height, pose.torso_height_m, 0.0, max_height, "m");
  if (problems.size() != before) return;
  const double lowest = plant::LowestFootPointHeight(model, pose);
  if (lowest <= 0.0) {
    std::ostringstream m;
    m << names.height << ": " << pose.torso_height_m << " m puts the feet " << -lowest
      << " m into the ground; allowed range (" << pose.torso_height_m - lowest << ", " << max_height
      << "] m for these leg angles";
    problems.push_back(m.str());
  }
}

std::vector<SpecField> DropSpec::Fields() {
  return {
      {"torso_height_m", &torso_height_m, "height", "Torso height at release (m)"},
      {"thigh_deg", &thigh_deg, "thigh-deg", "Thigh link angle, relative to the torso (deg)"},
      {"shank_deg", &shank_deg, "shank-deg", "Shank link angle, relative to the torso (deg)"},
      {"duration_s", &duration_s, "duration", "Robot time to run after the release (s)"},
  };
}

plant::StartPose DropSpec::pose() const {
  return plant::StartPose{torso_height_m, thigh_deg * kDegToRad, shank_deg * kDegToRad};
}

std::vector<std::string> DropSpec::Check(const plant::PlantModel& model) const {
  std::vector<std::string> problems;
  CheckRange(problems, "duration_s", duration_s, 0.001, kMaxDropDuration_s, "s");
  CheckHeldPose(model, pose(), {"torso_height_m", "thigh_deg", "shank_deg", kDegToRad, "deg"},
                problems);
  return problems;
}

std::unique_ptr<SequenceController> DropSpec::MakeController() const {
  return std::make_unique<DropController>(*this);
}

void DropController::Start(const plant::MotorCommand& holding, double control_period_s) {
  holding_ = holding;
  period_s_ = control_period_s;
}

ControlStatus DropController::Update(const Observation& o, plant::MotorCommand* command) {
  // The state at t = duration is observed, not advanced.
  if (o.t_s >= spec_.duration_s - 0.5 * period_s_) {
    settled_torso_height_m_ = o.torso.height_m;
    return ControlStatus::Done();
  }
  *command = holding_;
  return ControlStatus::Running();
}

std::vector<ResultField> DropController::Result() const {
  return {{"settled_torso_height_m", settled_torso_height_m_}};
}

}  // namespace kurmet::control
