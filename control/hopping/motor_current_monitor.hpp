// What the host knows of the motor currents, tick by tick: the Galil's PD current command
// (its gains are the host's: the setpoint sent against the encoder, and the encoder's rate),
// what the amplifier delivers of it (at most its peak, or its continuous current once its
// I^2 t allowance is spent: plant/servo.hpp's model of Table A.8, advanced once per tick)
// and whether a leg's two delivered currents exceed what its supply is sure to give (Table
// A.9: power over voltage, plant/dc_motor.hpp). The hopping state machine reports these per
// hop.
#pragma once

#include <array>

#include "plant/plant_model.hpp"
#include "plant/robot_interface.hpp"
#include "plant/servo.hpp"

namespace kurmet::control {

struct MotorCurrents {
  double peak_command_a = 0;    // the largest |PD current command| over the motors
  bool saturated = false;       // a command at or beyond the amplifier's peak
  bool folded_back = false;     // an amplifier limited to its continuous current
  bool supply_limited = false;  // a leg's delivered currents beyond its supply's bound
};

class MotorCurrentMonitor {
 public:
  explicit MotorCurrentMonitor(const plant::PlantModel& model) : model_(model) {}

  /// Cold amplifiers; the first tick's commands are measured against these held setpoints.
  void Start(const plant::MotorCommand& holding);
  /// The tick that ended: the setpoints of the last command against the motor angles
  /// measured now (motor side); then next is the command of the coming tick.
  MotorCurrents Update(const std::array<double, plant::kNumMotors>& measured_motor_rad,
                       const plant::MotorCommand& next, double period_s);

 private:
  const plant::PlantModel& model_;
  std::array<plant::ServoState, plant::kNumMotors> amplifier_{};  // the I^2 t heat
  std::array<double, plant::kNumMotors> setpoint_rad_{};
  std::array<double, plant::kNumMotors> previous_measured_rad_{};
  bool has_previous_ = false;
};

}  // namespace kurmet::control
