// The Galil DMC-4040 link: the robot interface (plant::RobotInterface) over the controller's
// Ethernet protocol, the second implementation beside the simulated robot. Controllers run
// on it unchanged: they read the sensors the host sees and write motor setpoints once a
// tick.
//
// One tick is one contour segment (DT: 2^DT servo samples, configs/galil.yaml). Write()
// sends the setpoints as the segment's increments (ContourFeed: no count lost to rounding)
// and returns when the controller has consumed a segment, so that settings.buffered_segments
// stay queued: the pace is the controller's own sample clock, which data records (DR, one a
// segment over UDP) carry, never the host's clock. A setpoint therefore takes effect
// buffered_segments ticks after it is written.
//
// Safety. Every record of a running sequence passes the host's interlocks (joints beyond
// their stops, motor speed, current: galil/link_interlocks.hpp). At connect the servo settings are
// sent (OE 1 turns a motor off beyond ER) and the watchdog program started
// (galil/watchdog_program.hpp): if the host stops streaming for any reason, the controller turns
// the motors off within buffered_segments segments and watchdog_samples samples (configs/galil.yaml
// link.*). At Prepare the commanded positions are set to the measured ones (SH) before the contour
// starts. Any link fault (a lost connection, a reply or record not in time, a '?', the controller's
// error code, a motor turned off by the controller, an emergency stop) ends the run: the link
// tries MO and AB 1, closes, and reports the fault; it never moves again by itself (the next
// Prepare reconnects). After a sequence (EndSequence) the contour ends and the motors hold
// with the servo on.
//
// On the real robot the torso is held by hand until the sequence starts. The link says
// where through three variables (kthigh, kshank: the pose's link angles; khand: the torso
// height, 0 = let go), which a controller ignores and galil-emu's virtual hand obeys.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "galil/command_channel.hpp"
#include "galil/galil_config.hpp"
#include "galil/link_interlocks.hpp"
#include "galil/link_mapping.hpp"
#include "galil/record_socket.hpp"
#include "plant/plant_model.hpp"
#include "plant/robot_interface.hpp"

namespace kurmet::galil {

class GalilLink final : public plant::RobotInterface {
 public:
  /// host_model: the host's model of the robot, for the start pose's motor angles and the
  /// sensor scales the host decodes with.
  GalilLink(GalilConfig config, std::shared_ptr<const plant::PlantModel> host_model);
  ~GalilLink() override;

  std::string backend() const override { return "galil"; }
  double control_period_s() const override { return ContourSegmentSeconds(config_); }
  /// Connects if not connected, ends a running contour, has the robot held in the pose,
  /// servoes the motors there from where they are and starts the contour holding them.
  plant::RobotStatus Prepare(const plant::StartPose& pose, plant::MotorCommand* holding) override;
  plant::SensorReadings Read() override;
  plant::RobotStatus Write(const plant::MotorCommand& command) override;
  plant::RobotStatus HoldMotors() override;

  /// Connects and sends the settings (Prepare does this when not connected).
  plant::RobotStatus Connect();
  /// Turns every motor off (MO) and aborts motion (AB 1), then closes: an emergency stop, or
  /// the end of the server. Best effort, from the owning thread; true if MO was accepted,
  /// now or, with the link already closed, by the fault that closed it (an emergency stop
  /// that RequestAbort let the link act on first).
  bool MotorsOff();
  /// From any thread: the link faults at its next exchange with the controller (an
  /// emergency stop while Prepare servoes the legs or a tick waits), turning the motors off.
  void RequestAbort();
  /// After a sequence: ends the contour (the watchdog disarmed first, then its terminator),
  /// so that the motors hold the last setpoints with the servo on until the next one.
  plant::RobotStatus EndSequence();

  /// Whether the link is up: readable from any thread.
  bool connected() const { return connected_.load(); }
  const GalilConfig& config() const { return config_; }
  /// The last data record taken (zeros before the first).
  const DataRecord& last_record() const { return record_; }

 private:
  plant::RobotStatus Fault(std::string why);
  /// MO, AB 1 (and DR 0 with stop_records), then CloseSockets; records whether MO got through.
  void TurnMotorsOffAndClose(bool stop_records);
  /// Frees the UDP handle (IHS=>-1) and closes both sockets.
  void CloseSockets();
  plant::RobotStatus StartContour(const plant::MotorCommand& start);
  plant::RobotStatus EndContour();
  /// After a running contour refused a segment: "; the controller's watchdog ..." when its
  /// trip flag says the watchdog ended the contour (the host was late), else "".
  std::string WatchdogTripNote(double timeout_s);
  /// Sends the setpoints as the next segment (its CD line followed by suffix).
  plant::RobotStatus SendSegment(const plant::MotorCommand& setpoints, std::string_view suffix,
                                 double timeout_s);
  /// Whether the last record has the status bit set on any motor's axis.
  bool AnyMotorAxis(std::uint16_t status_bit) const;
  /// Sends one segment and waits until the queue is back to buffered_segments.
  plant::RobotStatus Feed(const plant::MotorCommand& setpoints);
  /// The next record newer than the last one, checked for faults.
  plant::RobotStatus TakeRecord(double timeout_s);
  plant::MotorCommand MeasuredMotors() const;
  int QueuedSegments() const;

  GalilConfig config_;
  std::shared_ptr<const plant::PlantModel> host_model_;
  InterlockLimits interlocks_;
  CommandChannel channel_;
  RecordSocket records_;
  std::atomic<bool> connected_{false};
  std::atomic<bool> abort_requested_{false};
  int udp_handle_ = -1;  // the controller's handle of the record socket, once given

  DataRecord record_;
  std::int64_t samples_ = 0;        // the last record's sample counter, unwrapped
  std::int64_t start_samples_ = 0;  // robot time 0: the end of Prepare
  bool has_record_ = false;
  bool contour_running_ = false;
  bool motors_turned_off_ = false;  // the last MO was accepted, and no Connect since
  bool released_ = true;            // the hand has let go (khand=0 sent)
  ContourFeed feed_;
  std::optional<plant::MotorCommand> hold_;  // the setpoints held since the first HoldMotors()
  std::string fault_;                        // the fault that ended the run, until Prepare
};

/// The plant-configuration overrides that make the host's model tick at the link's segment:
/// its control period and its servo period (the host does not servo; the sample keeps the
/// ratio whole), written exactly (TM / 1024 ms is a multiple of 2^-15 s).
std::vector<std::string> HostModelOverrides(const GalilConfig& config);

}  // namespace kurmet::galil
