// The drop test of Sec. 2.5.2 as a controller: the torso held at a height with the legs
// posed, released at t = 0 with the motors holding their positions, run for a duration.
#pragma once

#include "control/sequence_kind.hpp"

namespace kurmet::control {

struct DropSpec final : SequenceSpec {
  double torso_height_m = 0.60;  // Sec. 2.5.2 nominal
  double thigh_deg = -10.0;      // link angle theta_t (relative to the torso), both legs
  double shank_deg = 10.0;       // link angle theta_s, both legs
  double duration_s = 3.0;       // robot time after the release

  std::vector<SpecField> Fields() override;
  std::vector<std::string> Check(const plant::PlantModel& model) const override;
  std::unique_ptr<SequenceController> MakeController() const override;
  double max_robot_time_s() const override { return duration_s; }
  plant::StartPose pose() const;
};

class DropController final : public SequenceController {
 public:
  explicit DropController(const DropSpec& spec) : spec_(spec) {}

  plant::StartPose start_pose() const override { return spec_.pose(); }
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;
  /// settled_torso_height_m: the torso height at the end (m).
  std::vector<ResultField> Result() const override;

  double settled_torso_height_m() const { return settled_torso_height_m_; }

 private:
  const DropSpec spec_;
  plant::MotorCommand holding_;
  double period_s_ = 0;
  double settled_torso_height_m_ = 0;
};

/// The pose checks shared by the held starts: the link angles within the joint limits, the
/// height within reach and the feet clear of the ground. Fields are named as given.
struct PoseFieldNames {
  const char* height;
  const char* thigh;
  const char* shank;
  double angle_unit_rad;  // 1 for rad fields, pi / 180 for deg fields
  const char* angle_unit;
};
void CheckHeldPose(const plant::PlantModel& model, const plant::StartPose& pose,
                   const PoseFieldNames& names, std::vector<std::string>& problems);

}  // namespace kurmet::control
