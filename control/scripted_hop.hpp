// A scripted hop with fixed thrusts: the benchmark and regression scenario for the plant
// until the hopping state machine lands. Released in the touchdown pose, it holds after
// touchdown, thrusts both legs with cubic-spline motor moves, returns the motors to the
// touchdown pose after lift-off and ends shortly after the next top of flight. Its triggers
// are the host's events (foot switches, boom encoders), like every controller's.
#pragma once

#include <array>

#include "control/cubic_spline.hpp"
#include "control/sequence_kind.hpp"

namespace kurmet::control {

struct ScriptedHopSpec final : SequenceSpec {
  double drop_torso_height_m = 0.60;
  double touchdown_deflection_rad = 0.26;  // Table 3.2 theta_defl (virtual leg vertical)
  double hold_s = 0.060;                   // Table 3.2 T_hd
  double thrust_time_s = 0.150;            // Table 3.2 T_thr
  double thigh_thrust_motor_rad = 60.0;    // fixed thrust angles, motor side
  double shank_thrust_motor_rad = 60.0;
  double return_time_s = 0.200;  // back to the touchdown pose after lift-off
  double max_duration_s = 3.0;
  double after_tof_s = 0.050;  // keep running this long past the hop's TOF

  std::vector<SpecField> Fields() override;
  std::vector<std::string> Check(const plant::PlantModel& model) const override;
  std::unique_ptr<SequenceController> MakeController() const override;
  double max_robot_time_s() const override { return max_duration_s; }
  plant::StartPose pose() const;
};

class ScriptedHopController final : public SequenceController {
 public:
  explicit ScriptedHopController(const ScriptedHopSpec& spec) : spec_(spec) {}

  plant::StartPose start_pose() const override { return spec_.pose(); }
  void Start(const plant::MotorCommand& holding, double control_period_s) override;
  ControlStatus Update(const Observation& observation, plant::MotorCommand* command) override;
  /// hop_tof_height_m: the TOF after the thrust (NaN if none was reached).
  std::vector<ResultField> Result() const override;

  double hop_tof_height_m() const { return hop_tof_height_m_; }

 private:
  enum class Phase { kFalling, kHold, kThrust, kFlight, kDone };

  const ScriptedHopSpec spec_;
  double period_s_ = 0;
  plant::MotorCommand touchdown_pose_;
  std::array<CubicSpline, plant::kNumMotors> motor_ = {CubicSpline::Hold(0), CubicSpline::Hold(0),
                                                       CubicSpline::Hold(0), CubicSpline::Hold(0)};
  Phase phase_ = Phase::kFalling;
  double phase_start_s_ = 0;
  double end_s_ = 0;  // kDone: the run ends at this time
  double hop_tof_height_m_ = 0;
};

}  // namespace kurmet::control
