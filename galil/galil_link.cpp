#include "galil/galil_link.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "galil/deadline.hpp"
#include "galil/link_interlocks.hpp"
#include "galil/number_format.hpp"
#include "galil/watchdog_program.hpp"
#include "plant/held_pose.hpp"

namespace kurmet::galil {
namespace {

using plant::RobotStatus;

RobotStatus Ok() {
  return RobotStatus{};
}

/// "ABCD": the motors' axes, as SH and CM name them.
std::string MotorAxes(const GalilConfig& config) {
  std::array<int, plant::kNumMotors> axes = config.motor_axis;
  std::sort(axes.begin(), axes.end());
  std::string letters;
  for (int a : axes) letters += AxisLetter(a);
  return letters;
}

/// "name=value" with the controller's four decimals.
std::string Assignment(const char* name, double value) {
  return std::string(name) + "=" + FormatGalilNumber(value, kMaxGalilDecimals);
}

// The virtual hand's variables (galil_link.hpp).
constexpr char kHandThighVariable[] = "kthigh";
constexpr char kHandShankVariable[] = "kshank";
constexpr char kHandHeightVariable[] = "khand";

/// ^R^V: the controller's model and firmware ("DMC4040 Rev 1.2f", galil.md §2.1).
constexpr char kIdentify[] = "\x12\x16";
/// The model this link drives: a DMC-40x0 (its record layout) with four axes (character 5).
constexpr char kModelPrefix[] = "DMC40";
constexpr std::size_t kAxesCharacter = 5;

}  // namespace

GalilLink::GalilLink(GalilConfig config, std::shared_ptr<const plant::PlantModel> host_model)
    : config_(std::move(config)),
      host_model_(std::move(host_model)),
      interlocks_(MakeInterlockLimits(host_model_->parameters, config_)) {}

GalilLink::~GalilLink() {
  if (channel_.open()) MotorsOff();
}

RobotStatus GalilLink::Fault(std::string why) {
  fault_ = std::move(why);
  TurnMotorsOffAndClose(/*stop_records=*/false);
  return RobotStatus{false, fault_};
}

bool GalilLink::MotorsOff() {
  if (!channel_.open()) return motors_turned_off_;
  TurnMotorsOffAndClose(/*stop_records=*/true);
  return motors_turned_off_;
}

void GalilLink::TurnMotorsOffAndClose(bool stop_records) {
  connected_ = false;
  contour_running_ = false;
  // Best effort, motors off first: AB without an argument would also end the watchdog
  // program, which stays armed (kwarm) in case MO does not get through.
  motors_turned_off_ = channel_.open() && channel_.Command("MO", config_.link.setup_timeout_s).ok();
  if (channel_.open()) (void)channel_.Command("AB 1", config_.link.setup_timeout_s);
  if (stop_records && channel_.open()) (void)channel_.Command("DR 0", config_.link.setup_timeout_s);
  CloseSockets();
}

void GalilLink::CloseSockets() {
  // The UDP handle is freed by the controller only when told (a TCP handle goes with its
  // connection): from the UDP socket itself, and again over TCP at the next connect in case
  // this datagram is lost.
  if (records_.open()) records_.SendBestEffort("IHS=>-1\r");
  channel_.Close();
  records_.Close();
}

void GalilLink::RequestAbort() {
  abort_requested_.store(true);
}

RobotStatus GalilLink::Connect() {
  connected_ = false;
  contour_running_ = false;
  motors_turned_off_ = false;
  has_record_ = false;
  const double timeout = config_.link.setup_timeout_s;
  auto fail = [&](const std::string& why) { return Fault(why); };
  if (auto c = channel_.Connect(config_.host, config_.tcp_port, config_.link.connect_timeout_s);
      !c.ok()) {
    return fail(c.problem());
  }
  if (auto d = channel_.Drain(0.05); !d.ok()) return fail(d.problem());
  const Result<std::string> id = channel_.Query(kIdentify, timeout);
  if (!id.ok()) return fail(id.problem());
  const std::string& model = id.value();
  if (model.rfind(kModelPrefix, 0) != 0 || model.size() <= kAxesCharacter ||
      model[kAxesCharacter] != '4') {
    return fail("galil: the controller is '" + model.substr(0, 40) +
                "'; this link drives a 4-axis DMC-40x0");
  }
  const Result<std::string> qz = channel_.Query("QZ", timeout);
  if (!qz.ok()) return fail(qz.problem());
  const Result<std::vector<double>> qz_numbers = ParseGalilNumbers(qz.value());
  if (!qz_numbers.ok()) return fail("galil: QZ: " + qz_numbers.problem());
  if (auto size = RecordBytesFromQz(qz_numbers.value()); !size.ok()) {
    return fail("galil: QZ: " + size.problem());
  }
  // Reading TC1 clears a code latched before this connection (galil.md §1.5: 123 after a
  // cable pull).
  if (auto tc = channel_.Exchange("TC1", ReplyFormat::kErrorCode, timeout); !tc.ok()) {
    return fail(tc.problem());
  }
  if (auto r = channel_.Command("DR 0", timeout); !r.ok()) return fail(r.problem());
  if (udp_handle_ >= 0) {
    // The handle of this link's previous session, if the controller still holds it.
    (void)channel_.Command(std::string("IH") + static_cast<char>('A' + udp_handle_) + "=>-1",
                           timeout);
    if (!channel_.open()) return fail("galil: the connection closed while freeing a handle");
  }
  if (auto r = records_.Open(config_.host, config_.udp_port); !r.ok()) return fail(r.problem());
  const Result<int> handle = records_.AskHandle(timeout);
  if (!handle.ok()) return fail(handle.problem());
  udp_handle_ = handle.value();

  const Result<std::vector<std::string>> setup = ServoSetupCommands(config_);
  if (!setup.ok()) return fail("galil: " + setup.problem());
  for (const std::string& line : setup.value()) {
    if (auto r = channel_.Command(line, timeout); !r.ok()) return fail(r.problem());
  }
  // A watchdog left running by an earlier session must stop before a download (TC 17).
  if (auto r = channel_.Command(std::string("HX ") + kWatchdogThread, timeout); !r.ok()) {
    return fail(r.problem());
  }
  if (auto r = channel_.SendUncounted(WatchdogDownload(), timeout); !r.ok()) {
    return fail(r.problem());
  }
  for (const std::string& line :
       {Assignment(kWatchdogArmedVariable, 0),
        Assignment(kWatchdogSamplesVariable, config_.link.watchdog_samples),
        std::string("XQ ") + kWatchdogLabel + "," + kWatchdogThread,
        "DR " + std::to_string(1 << config_.contour_dt) + "," + std::to_string(handle.value())}) {
    if (auto r = channel_.Command(line, timeout); !r.ok()) return fail(r.problem());
  }
  connected_ = true;
  fault_.clear();
  return Ok();
}

RobotStatus GalilLink::TakeRecord(double timeout_s) {
  if (abort_requested_.exchange(false)) return Fault("galil: emergency stop");
  const SteadyClock::time_point deadline = DeadlineAfter(timeout_s);
  for (;;) {
    Result<DataRecord> r = records_.Receive(deadline);
    if (!r.ok()) return Fault(r.problem());
    if (!has_record_) {
      samples_ = r.value().sample_number;
    } else {
      const Result<std::int64_t> unwrapped = UnwrapSampleNumber(samples_, r.value().sample_number);
      if (!unwrapped.ok()) continue;  // a duplicate or late datagram
      samples_ = unwrapped.value();
    }
    record_ = std::move(r.value());
    has_record_ = true;
    break;
  }
  if (record_.error_code != 0) {
    return Fault("galil: the controller latched error " + std::to_string(record_.error_code));
  }
  if (contour_running_ && released_) {
    if (std::string broken = CheckInterlocks(record_, config_, interlocks_); !broken.empty()) {
      return Fault("galil: " + broken);
    }
  }
  if (contour_running_) {
    for (int m = 0; m < plant::kNumMotors; ++m) {
      const AxisRecord& axis = record_.axes[config_.motor_axis[m]];
      if (axis.status & kStatusMotorOff) {
        return Fault(std::string("galil: the controller turned motor ") + kMotorNames[m] +
                     " (axis " + AxisLetter(config_.motor_axis[m]) + ") off, stop code " +
                     std::to_string(axis.stop_code) +
                     " (8: position error beyond ER; the watchdog when the host fell silent)");
      }
    }
  }
  return Ok();
}

int GalilLink::QueuedSegments() const {
  return static_cast<int>(kContourBufferSegments) - static_cast<int>(record_.contour_buffer_free);
}

plant::MotorCommand GalilLink::MeasuredMotors() const {
  plant::MotorCommand measured;
  measured.motor_setpoint_rad = DecodeRecordSensors(record_, config_).motor_angle_rad;
  return measured;
}

bool GalilLink::AnyMotorAxis(std::uint16_t status_bit) const {
  return std::any_of(config_.motor_axis.begin(), config_.motor_axis.end(),
                     [&](int axis) { return (record_.axes[axis].status & status_bit) != 0; });
}

RobotStatus GalilLink::SendSegment(const plant::MotorCommand& setpoints, std::string_view suffix,
                                   double timeout_s) {
  const Result<AxisCounts> segment = NextContourSegment(setpoints, config_, &feed_);
  if (!segment.ok()) return Fault("galil: " + segment.problem());
  const Result<std::string> line = FormatContourSegment(segment.value());
  if (!line.ok()) return Fault("galil: " + line.problem());
  if (auto r = channel_.Command(line.value() + std::string(suffix), timeout_s); !r.ok()) {
    return Fault(r.problem() + WatchdogTripNote(timeout_s));
  }
  return Ok();
}

std::string GalilLink::WatchdogTripNote(double timeout_s) {
  if (!contour_running_ || !channel_.open()) return "";
  const Result<std::string> trip =
      channel_.Query(std::string("MG ") + kWatchdogTripVariable, timeout_s);
  if (!trip.ok()) return "";
  const Result<double> tripped = ParseGalilNumber(trip.value());
  if (!tripped.ok() || tripped.value() != 1.0) return "";
  return "; the controller's watchdog had turned the motors off: no contour segment reached it "
         "for " +
         std::to_string(config_.link.watchdog_samples) +
         " samples beyond the buffered ones (the host was late)";
}

RobotStatus GalilLink::Feed(const plant::MotorCommand& setpoints) {
  if (RobotStatus s = SendSegment(setpoints, "", config_.link.loop_timeout_s); !s.ok) return s;
  do {
    if (RobotStatus s = TakeRecord(config_.link.loop_timeout_s); !s.ok) return s;
  } while (QueuedSegments() > config_.link.buffered_segments);
  return Ok();
}

RobotStatus GalilLink::StartContour(const plant::MotorCommand& start) {
  const double timeout = config_.link.setup_timeout_s;
  feed_ = StartContourFeed(record_);
  for (const std::string& line : {"CM " + MotorAxes(config_), std::string("DT -1")}) {
    if (auto r = channel_.Command(line, timeout); !r.ok()) return Fault(r.problem());
  }
  // Pre-load the queue with the start, then run it (galil.md §2.5's typical sequence).
  // "=dt": segments sent while paused (DT -1) carry their time (galil.md §2.5).
  const std::string timed = "=" + std::to_string(config_.contour_dt);
  for (int s = 0; s < config_.link.buffered_segments; ++s) {
    if (RobotStatus st = SendSegment(start, timed, timeout); !st.ok) return st;
  }
  for (const std::string& line :
       {"DT " + std::to_string(config_.contour_dt), Assignment(kWatchdogArmedVariable, 1)}) {
    if (auto r = channel_.Command(line, timeout); !r.ok()) return Fault(r.problem());
  }
  contour_running_ = true;
  // Records sent before the contour ran show its queue empty: the pace starts from fresh ones.
  records_.DropQueued();
  return Ok();
}

RobotStatus GalilLink::EndContour() {
  const double timeout = config_.link.setup_timeout_s;
  if (auto r = channel_.Command(Assignment(kWatchdogArmedVariable, 0), timeout); !r.ok()) {
    return Fault(r.problem());
  }
  contour_running_ = false;
  // A fresh record says whether the contour still runs (the watchdog or an error may have
  // ended it): a terminator to an ended contour would be rejected.
  records_.DropQueued();
  has_record_ = false;
  if (RobotStatus s = TakeRecord(timeout); !s.ok) return s;
  if (!AnyMotorAxis(kStatusContour)) return Ok();
  if (auto r = channel_.Command("CD 0,0,0,0=0", timeout); !r.ok()) return Fault(r.problem());
  const SteadyClock::time_point deadline = DeadlineAfter(timeout);
  for (;;) {
    if (RobotStatus s = TakeRecord(timeout); !s.ok) return s;
    if (!AnyMotorAxis(kStatusContour)) return Ok();
    if (SteadyClock::now() > deadline) {
      return Fault("galil: the contour did not end within " + FormatGalilNumber(timeout, 3) + " s");
    }
  }
}

RobotStatus GalilLink::Prepare(const plant::StartPose& pose, plant::MotorCommand* holding) {
  hold_.reset();
  if (pose.horizontal_velocity_m_s != 0.0) {
    return RobotStatus{false,
                       "galil: a start in motion (horizontal velocity) needs a simulated robot; "
                       "the real robot starts at rest"};
  }
  if (!connected_) {
    if (RobotStatus s = Connect(); !s.ok) return s;
  }
  fault_.clear();
  abort_requested_.store(false);
  if (contour_running_) {
    if (RobotStatus s = EndContour(); !s.ok) return s;
  }
  const double timeout = config_.link.setup_timeout_s;
  // The robot is placed in the pose by hand, motors off.
  for (const std::string& line : {std::string("MO"), Assignment(kHandThighVariable, pose.thigh_rad),
                                  Assignment(kHandShankVariable, pose.shank_rad),
                                  Assignment(kHandHeightVariable, pose.torso_height_m)}) {
    if (auto r = channel_.Command(line, timeout); !r.ok()) return Fault(r.problem());
  }
  released_ = false;
  // A fresh record: the counter restarts its unwrapping here (records queued while idle may
  // be older than 32767 samples).
  records_.DropQueued();
  has_record_ = false;
  if (RobotStatus s = TakeRecord(timeout); !s.ok) return s;
  // Commanded positions equal to the measured ones before servoing (SH), then the contour
  // from there.
  if (auto r = channel_.Command("SH " + MotorAxes(config_), timeout); !r.ok()) {
    return Fault(r.problem());
  }
  // Records sent before SH took effect may still be queued: the servo is on once a record
  // says so.
  const SteadyClock::time_point servo_deadline = DeadlineAfter(timeout);
  for (;;) {
    if (RobotStatus s = TakeRecord(timeout); !s.ok) return s;
    if (!AnyMotorAxis(kStatusMotorOff)) break;
    if (SteadyClock::now() > servo_deadline) return Fault("galil: SH did not turn the motors on");
  }
  const plant::MotorCommand start = MeasuredMotors();
  if (RobotStatus s = StartContour(start); !s.ok) return s;

  plant::MotorCommand target;
  const plant::HeldPose held = plant::MakeHeldPose(*host_model_, pose);
  for (int m = 0; m < plant::kNumMotors; ++m) {
    target.motor_setpoint_rad[m] = held.motor_setpoints_rad[m];
  }
  double largest_rad = 0;
  for (int m = 0; m < plant::kNumMotors; ++m) {
    largest_rad =
        std::max(largest_rad, std::abs(target.motor_setpoint_rad[m] - start.motor_setpoint_rad[m]));
  }
  const int ramp_segments =
      std::max(1, static_cast<int>(std::ceil(largest_rad / (config_.link.prepare_motor_speed_rad_s *
                                                            control_period_s()))));
  for (int s = 1; s <= ramp_segments + config_.link.buffered_segments; ++s) {
    const double f = std::min(1.0, static_cast<double>(s) / ramp_segments);
    plant::MotorCommand step;
    for (int m = 0; m < plant::kNumMotors; ++m) {
      step.motor_setpoint_rad[m] = start.motor_setpoint_rad[m] +
                                   f * (target.motor_setpoint_rad[m] - start.motor_setpoint_rad[m]);
    }
    if (RobotStatus st = Feed(step); !st.ok) return st;
  }
  start_samples_ = samples_;
  *holding = target;
  return Ok();
}

RobotStatus GalilLink::EndSequence() {
  if (!contour_running_ || !channel_.open()) return Ok();
  return EndContour();
}

plant::SensorReadings GalilLink::Read() {
  if (!has_record_) return {};
  const double t_s = static_cast<double>(samples_ - start_samples_) * SampleTimeSeconds(config_);
  return ToSensorReadings(record_, config_, host_model_->parameters.sensors, t_s);
}

RobotStatus GalilLink::Write(const plant::MotorCommand& command) {
  if (!fault_.empty()) return RobotStatus{false, fault_};
  if (!contour_running_) return RobotStatus{false, "galil: Write before Prepare"};
  if (!released_) {
    // The hand lets go at the first tick of the sequence.
    if (auto r = channel_.Command(Assignment(kHandHeightVariable, 0), config_.link.loop_timeout_s);
        !r.ok()) {
      return Fault(r.problem());
    }
    released_ = true;
  }
  hold_.reset();
  return Feed(command);
}

RobotStatus GalilLink::HoldMotors() {
  if (!fault_.empty()) return RobotStatus{false, fault_};
  if (!contour_running_) return RobotStatus{false, "galil: HoldMotors before Prepare"};
  if (!hold_) hold_ = MeasuredMotors();
  return Feed(*hold_);
}

std::vector<std::string> HostModelOverrides(const GalilConfig& config) {
  auto exact = [](double seconds) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", seconds);
    return std::string(text);
  };
  return {"integration.control_period_s=" + exact(ContourSegmentSeconds(config)),
          "position_loop.servo_period_s=" + exact(SampleTimeSeconds(config))};
}

}  // namespace kurmet::galil
