// The one interface every controller talks to: read the sensors, write motor setpoints,
// once per control tick (1 kHz). Implemented by the simulated robot (plant/) and, later,
// by the Galil DMC-4040 link; controllers never know which one runs.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace kurmet::plant {

inline constexpr int kNumMotors = 4;  // right thigh, right shank, left thigh, left shank

/// What the host receives from the Galil each tick, in the Galil's own units.
struct SensorReadings {
  double t_s = 0;
  std::array<std::int64_t, kNumMotors> motor_counts{};  // motor encoders, motor side
  std::int64_t boom_yaw_counts = 0;                     // theta_B1
  std::int64_t boom_pitch_counts = 0;                   // theta_B2 (pi/2 when the boom is level)
  std::int64_t torso_counts = 0;                        // theta_torso (pinned)
  std::array<std::int32_t, 4>
      joint_potentiometer_adc{};       // right hip, right knee, left hip, left knee
  std::array<bool, 2> foot_contact{};  // right, left foot switches
};

/// Motor position setpoints for the coming tick (motor side, rad): the Galil's contour.
struct MotorCommand {
  std::array<double, kNumMotors> motor_setpoint_rad{};
};

struct RobotStatus {
  bool ok = true;
  std::string message;  // why not ok
};

/// Where a sequence starts: the torso held in the air at a height (App. C) with both legs
/// posed at these link angles (relative to the torso), the motors holding them. The drop of
/// Sec. 2.5.2 starts so; the robot is let go at the first tick of the sequence. A start with
/// a horizontal velocity is a top of flight in motion, the start of a training hop (Table 3.4):
/// only a simulated robot can be prepared so (a robot on its boom is held still by hand).
struct StartPose {
  double torso_height_m = 0.60;
  double thigh_rad = 0;                // theta_t, both legs
  double shank_rad = 0;                // theta_s, both legs
  double horizontal_velocity_m_s = 0;  // of the torso along the boom's circle (Eq. C.2)
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  virtual std::string backend() const = 0;
  virtual double control_period_s() const = 0;
  /// Brings the robot to the pose with the motors holding it and fills *holding with the
  /// setpoints that hold it there; robot time restarts at 0. (The simulated robot starts
  /// afresh in the pose; the Galil link servos the motors there while the torso is held.)
  virtual RobotStatus Prepare(const StartPose& pose, MotorCommand* holding) = 0;
  /// Sensors at the current tick.
  virtual SensorReadings Read() = 0;
  /// Sends the setpoints and returns once the tick they apply to has elapsed.
  virtual RobotStatus Write(const MotorCommand& command) = 0;
  /// Safe stop, one tick of it: like Write(), but the setpoints are the motor positions
  /// measured at the first HoldMotors() since the last accepted Write(), so repeated calls
  /// keep the motors where they stopped. A Write() of a valid command resumes motion.
  virtual RobotStatus HoldMotors() = 0;
};

}  // namespace kurmet::plant
