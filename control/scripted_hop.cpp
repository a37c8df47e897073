#include "control/scripted_hop.hpp"

#include <cmath>
#include <limits>

#include "control/drop.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {
namespace {

constexpr double kMaxDuration_s = 600.0;
constexpr double kMaxPhaseTime_s = 10.0;
// A thrust of this much at the motor is 1.2 rad at the link through the 126:1 gearbox, more
// than a leg's stroke.
constexpr double kMaxThrustMotor_rad = 150.0;

}  // namespace

std::vector<SpecField> ScriptedHopSpec::Fields() {
  return {
      {"drop_torso_height_m", &drop_torso_height_m, "height", "Torso height at release (m)"},
      {"touchdown_deflection_rad", &touchdown_deflection_rad, "touchdown-deflection",
       "Leg deflection of the touchdown pose: thigh -d, shank +d (rad)"},
      {"hold_s", &hold_s, "hold", "Hold after touchdown before the thrust (s)"},
      {"thrust_time_s", &thrust_time_s, "thrust-time", "Duration of the thrust moves (s)"},
      {"thigh_thrust_motor_rad", &thigh_thrust_motor_rad, "thigh-thrust",
       "Thigh motor thrust, motor side (rad)"},
      {"shank_thrust_motor_rad", &shank_thrust_motor_rad, "shank-thrust",
       "Shank motor thrust, motor side (rad)"},
      {"return_time_s", &return_time_s, "return-time",
       "Return to the touchdown pose after lift-off (s)"},
      {"max_duration_s", &max_duration_s, "max-duration", "Longest robot time to run (s)"},
      {"after_tof_s", &after_tof_s, "after-tof", "Robot time to run on past the hop's TOF (s)"},
  };
}

plant::StartPose ScriptedHopSpec::pose() const {
  return plant::StartPose{drop_torso_height_m, -touchdown_deflection_rad, touchdown_deflection_rad};
}

std::vector<std::string> ScriptedHopSpec::Check(const plant::PlantModel& model) const {
  std::vector<std::string> problems;
  CheckRange(problems, "hold_s", hold_s, 0.0, kMaxPhaseTime_s, "s");
  CheckRange(problems, "thrust_time_s", thrust_time_s, 0.001, kMaxPhaseTime_s, "s");
  CheckRange(problems, "return_time_s", return_time_s, 0.001, kMaxPhaseTime_s, "s");
  CheckRange(problems, "thigh_thrust_motor_rad", thigh_thrust_motor_rad, 0.0, kMaxThrustMotor_rad,
             "rad");
  CheckRange(problems, "shank_thrust_motor_rad", shank_thrust_motor_rad, 0.0, kMaxThrustMotor_rad,
             "rad");
  CheckRange(problems, "max_duration_s", max_duration_s, 0.001, kMaxDuration_s, "s");
  CheckRange(problems, "after_tof_s", after_tof_s, 0.0, kMaxPhaseTime_s, "s");
  // The pose is one number here: thigh -d and shank +d, so the knee bends by 2 d.
  const auto& lim = model.parameters.joint_limits;
  const double max_deflection = std::min(lim.hip_max_rad, 0.5 * lim.knee_max_rad);
  CheckRange(problems, "touchdown_deflection_rad", touchdown_deflection_rad, 0.0, max_deflection,
             "rad");
  if (problems.empty()) {
    CheckHeldPose(
        model, pose(),
        {"drop_torso_height_m", "touchdown_deflection_rad", "touchdown_deflection_rad", 1.0, "rad"},
        problems);
  }
  return problems;
}

std::unique_ptr<SequenceController> ScriptedHopSpec::MakeController() const {
  return std::make_unique<ScriptedHopController>(*this);
}

void ScriptedHopController::Start(const plant::MotorCommand& holding, double control_period_s) {
  period_s_ = control_period_s;
  touchdown_pose_ = holding;
  for (int a = 0; a < plant::kNumMotors; ++a) {
    motor_[a] = CubicSpline::Hold(holding.motor_setpoint_rad[a]);
  }
  phase_ = Phase::kFalling;
  hop_tof_height_m_ = std::numeric_limits<double>::quiet_NaN();
}

ControlStatus ScriptedHopController::Update(const Observation& o, plant::MotorCommand* command) {
  const double t = o.t_s;
  if (o.event) {
    using Kind = HopEvent::Kind;
    if (o.event->kind == Kind::kTouchdown && phase_ == Phase::kFalling) {
      phase_ = Phase::kHold;
      phase_start_s_ = t;
    } else if (o.event->kind == Kind::kLiftoff && phase_ == Phase::kThrust) {
      phase_ = Phase::kFlight;
      for (int a = 0; a < plant::kNumMotors; ++a) {
        motor_[a] = CubicSpline(t, motor_[a].Position(t), motor_[a].Rate(t),
                                touchdown_pose_.motor_setpoint_rad[a], spec_.return_time_s);
      }
    } else if (o.event->kind == Kind::kTof && phase_ == Phase::kFlight) {
      hop_tof_height_m_ = o.event->torso_height_m;
      phase_ = Phase::kDone;
      end_s_ = t + spec_.after_tof_s;
    }
  }
  if (phase_ == Phase::kHold && t - phase_start_s_ >= spec_.hold_s - 1e-9) {
    phase_ = Phase::kThrust;
    for (int a = 0; a < plant::kNumMotors; ++a) {
      // Thigh motors thrust positive, shank motors negative (Table 3.1).
      const double thrust = plant::kUseaDirection[a] * (a % 2 == 0 ? spec_.thigh_thrust_motor_rad
                                                                   : spec_.shank_thrust_motor_rad);
      motor_[a] = CubicSpline(t, motor_[a].Position(t), 0.0, motor_[a].Position(t) + thrust,
                              spec_.thrust_time_s);
    }
  }
  if ((phase_ == Phase::kDone && t >= end_s_ - 1e-9) || t >= spec_.max_duration_s - 1e-9) {
    return ControlStatus::Done();
  }
  for (int a = 0; a < plant::kNumMotors; ++a) {
    command->motor_setpoint_rad[a] = motor_[a].Position(t + period_s_);
  }
  return ControlStatus::Running();
}

std::vector<ResultField> ScriptedHopController::Result() const {
  return {{"hop_tof_height_m", hop_tof_height_m_}};
}

}  // namespace kurmet::control
