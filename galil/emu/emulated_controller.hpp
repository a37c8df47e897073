// The emulated DMC-4040: its state (per axis servo on/off, reference, stop code, the
// servo settings; the contour buffer; variables; the latched error code; the Ethernet
// handles and their DR streams; TIME) and the plant behind it, without sockets. Execute
// answers one command line with the exact reply bytes of galil.md §1.3 (one terminator per
// ';' sub-command; QR's record then ':'), Sample advances one servo sample and returns the
// DR records due. Not thread-safe: the server calls both under one mutex.
//
// Emulator-only hooks, all plain variable assignments a real controller would accept:
// kthigh=<rad> and kshank=<rad> (both legs' link angles relative to the torso), then
// khand=<m> > 0: the virtual hand holds the robot still with its torso at that height (the
// plant restarts in plant::MakeHeldPose, every motor off, the encoders those of the held
// pose); khand=0 lets go. The controller powers up held at plant::StartPose's defaults
// (khand = 0.6, kthigh = kshank = 0). kwdog, kwdtrip and kwdtime belong to the watchdog
// (contour_watchdog.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "galil/data_record.hpp"
#include "galil/emu/contour_buffer.hpp"
#include "galil/emu/contour_watchdog.hpp"
#include "galil/emu/downloaded_program.hpp"
#include "galil/emu/emulated_plant.hpp"
#include "galil/emu/error_codes.hpp"
#include "galil/emu/galil_sensors.hpp"
#include "galil/emu/servo_filter.hpp"
#include "galil/galil_config.hpp"
#include "plant/plant_parameters.hpp"

namespace kurmet::galil::emu {

struct Command;

/// What one sub-command replies: its bytes, or the error it is rejected with ('?').
struct CommandOutcome {
  std::string reply;  // ":" or "data\r\n:" (or QR's record then ':')
  std::optional<ErrorCode> error;
};

/// The Ethernet handles A-H (galil.md §1.1).
inline constexpr int kNumHandles = 8;
/// TM at power-up: 1000, a 976.5625 µs sample (galil.md §2.3).
inline constexpr double kPowerUpSampleTm = 1000;
/// The sample in seconds for a TM: TM / 1024 ms (galil.md §2.3).
double SampleSecondsForTm(double tm);

// Stop codes (galil.md §2.9) the emulator sets besides the contour's 50 / 51.
/// Choice: what SC reads at power-up (the brief has no power-up value): 1, stopped.
inline constexpr std::uint8_t kStopAtPowerUp = 1;
inline constexpr std::uint8_t kStopByST = 4;
inline constexpr std::uint8_t kStopByAB = 7;
/// Off-on-error, and (choice) the watchdog's trip.
inline constexpr std::uint8_t kStopByOffOnError = 8;

enum class HandleKind { kFree, kTcp, kUdp };

struct HandleInfo {
  HandleKind kind = HandleKind::kFree;
  std::string peer_ip;  // dotted quad
  int peer_port = 0;
  int local_port = 0;
};

class EmulatedController {
 public:
  /// wiring: configs/galil.yaml (the link's own); plant: validated plant parameters.
  EmulatedController(const GalilConfig& wiring, const plant::PlantParameters& plant);

  /// A new master: the lowest free handle (0 = A ... 7 = H), nullopt when all 8 are taken.
  std::optional<int> OpenHandle(HandleKind kind, std::string peer_ip, int peer_port,
                                int local_port);
  /// The connection of a handle has gone: the handle is free again (its DR stream stops; if
  /// it is the TCP handle that issued the running CM, a running watchdog trips).
  void CloseHandle(int handle);
  /// Handles IH closed since the last call: the server closes their connections.
  std::vector<int> TakeClosedHandles();
  const HandleInfo& handle(int h) const { return handles_[h]; }

  /// The reply bytes to one command line (its CR removed) from a handle.
  std::string Execute(int handle, std::string_view line);

  struct RecordDelivery {
    int handle = 0;
    std::array<std::uint8_t, kRecordBytes> record{};
  };
  /// One servo sample: the contour, the servo of every axis, the plant, the watchdog; then
  /// TIME advances and the DR records due are returned.
  std::vector<RecordDelivery> Sample();

  /// Every motor off, as MO (the server's shutdown).
  void MotorsOff();
  /// The address TH reports for the controller (the server's listening address).
  void SetControllerAddress(std::string ip) { controller_ip_ = std::move(ip); }

  double sample_s() const { return SampleSecondsForTm(tm_); }
  std::uint64_t time_samples() const { return time_; }
  DataRecord Record() const;

  // Ground truth for tests.
  const EmulatedPlant& plant() const { return plant_; }
  /// The amplifier currents of the last sample, per axis A-D.
  const std::array<double, kNumAxes>& last_current_a() const { return current_a_; }
  std::optional<double> Variable(const std::string& name) const;

 private:
  struct Axis {
    bool motor_off = true;
    std::int64_t reference_counts = 0;
    std::int64_t position_offset_counts = 0;  // DP: position = encoder + offset
    std::uint8_t stop_code = kStopAtPowerUp;
    ServoGains gains;
    std::int64_t error_limit_counts = 16384;  // ER (galil.md §2.3 default); -1: off
    int off_on_error = 0;                     // OE
    AxisServoState servo;
    double command_v = 0;
  };

  // Replies of one sub-command (command_interpreter.cpp).
  using Outcome = CommandOutcome;
  Outcome Run(int handle, const Command& command);
  Outcome RunCommand(int handle, const Command& command);
  Outcome AssignVariable(const std::string& name, std::string_view value_text);
  Outcome AssignAxisSetting(const Command& command);
  Outcome AxisSettings(const Command& command);
  Outcome Interrogate(const Command& command);
  Outcome Message(std::string_view arguments);
  Outcome ContourData(int handle, std::string_view arguments);
  Outcome ContourMode(int handle, std::string_view arguments);
  Outcome ContourTime(std::string_view arguments);
  Outcome DataRecordRate(int handle, std::string_view arguments);
  Outcome HandleCommand(int handle, std::string_view arguments);
  Outcome ExecuteProgram(std::string_view arguments);
  Outcome HaltProgram(std::string_view arguments);
  Outcome SampleTime(std::string_view arguments);
  Outcome TellHandles() const;
  Outcome TellError(std::string_view arguments);

  // Operands (operands.cpp): _CM, _MOA, TIME, @AN[n], @IN[n], variables, numbers.
  std::optional<double> Operand(std::string_view text) const;

  // State changes (emulated_controller.cpp).
  GalilInputs Inputs() const;
  std::int64_t Position(const GalilInputs& in, int axis) const;
  std::int64_t Reference(const GalilInputs& in, int axis) const;
  void MotorOff(int axis);
  void ServoHere(int axis, const GalilInputs& in);
  /// Ends contour mode: buffer flushed, status bit 6 cleared, the contour axes' stop code.
  void EndContour(std::uint8_t stop_code);
  void AbortMotion(bool abort_programs);
  void StopMotion(const std::array<bool, kNumAxes>& axes);
  void TripWatchdog();
  void HoldRobot(const plant::StartPose& pose);
  std::optional<ErrorCode> ValidateHand(double height_m) const;
  void SetSampleTm(double tm);
  bool Contouring() const { return contour_active_; }
  std::uint16_t AxisStatus(int axis) const;

  GalilConfig wiring_;
  EmulatedPlant plant_;
  double tm_ = kPowerUpSampleTm;
  std::uint64_t time_ = 0;  // TIME: servo samples since power-up
  std::array<Axis, kNumAxes> axes_{};
  std::array<double, kNumAxes> current_a_{};
  std::array<double, kNumAxes> velocity_counts_s_{};
  std::array<std::int64_t, kNumAxes> last_position_counts_{};
  bool have_last_position_ = false;

  // Contour mode (galil.md §2.5).
  std::array<bool, kNumAxes> contour_axes_{};
  bool contour_active_ = false;     // CM given, its terminator not yet reached
  bool contour_paused_ = false;     // DT -1
  int contour_dt_ = 1;              // DT (galil.md §2.5: 1 on the DMC-40x0)
  bool terminator_queued_ = false;  // CD 0,0,0,0=0 received
  bool contour_has_run_ = false;    // a segment ran since CM
  int contour_handle_ = -1;         // the handle that issued CM
  ContourBuffer contour_;

  std::map<std::string, double> variables_;
  ErrorCode latched_error_ = ErrorCode::kNone;

  std::array<HandleInfo, kNumHandles> handles_{};
  std::vector<int> closed_handles_;
  std::array<int, kNumHandles> record_period_samples_{};  // DR n per target handle, 0 = off
  std::array<int, kNumHandles> record_countdown_{};
  std::array<bool, kNumHandles> downloading_{};
  std::array<std::vector<std::string>, kNumHandles> download_lines_{};
  int unsolicited_handle_ = -1;  // CF (-1: the serial port, the default)
  int unsolicited_mode_ = 2;     // CW: 1 sets the high bit of unsolicited bytes, 2 does not
  std::array<int, kNumAnalogInputs> analog_range_{};  // AQ per input (2: ±10 V)

  std::string controller_ip_ = "127.0.0.1";
  DownloadedProgram program_;
  ContourWatchdog watchdog_;
};

}  // namespace kurmet::galil::emu
