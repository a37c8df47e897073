#include "galil/emu/emulated_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plant/held_pose.hpp"

namespace kurmet::galil::emu {
namespace {

/// The record's switches byte with no limit switch tripped: with the default CN
/// (active-low limits) the forward and reverse limit bits read 1 (galil.md §3.2).
constexpr std::uint8_t kSwitchesNoLimit = (1u << 2) | (1u << 3);
/// The record's velocity field: 64 x TV, counts/s (galil.md §3.2; documented for TM 1000,
/// UNVERIFIED at other TM: the emulator keeps the factor, as the link decodes it).
constexpr double kVelocityRawPerCountPerSecond = 64.0;
/// Choice: the record's handle status byte for a free, a TCP and a UDP handle (galil.md §3.1
/// gives no values).
constexpr std::uint8_t kHandleStatusTcp = 1;
constexpr std::uint8_t kHandleStatusUdp = 2;
/// Choice: what the S and T planes' buffers report (no coordinated motion: empty).
constexpr std::uint16_t kPlaneBufferFree = 511;

std::int32_t ToInt32(double value) {
  if (!std::isfinite(value)) return 0;
  return static_cast<std::int32_t>(std::clamp(std::round(value), -2147483648.0, 2147483647.0));
}

}  // namespace

double SampleSecondsForTm(double tm) {
  return tm / 1024.0 * 1e-3;
}

EmulatedController::EmulatedController(const GalilConfig& wiring,
                                       const plant::PlantParameters& plant)
    : wiring_(wiring), plant_(plant, SampleSecondsForTm(kPowerUpSampleTm), plant::StartPose{}) {
  const plant::StartPose pose;
  variables_["khand"] = pose.torso_height_m;
  variables_["kthigh"] = pose.thigh_rad;
  variables_["kshank"] = pose.shank_rad;
  analog_range_.fill(2);  // AQ 2, ±10 V: the DMC-40x0's default (galil.md §2.4)
}

std::optional<int> EmulatedController::OpenHandle(HandleKind kind, std::string peer_ip,
                                                  int peer_port, int local_port) {
  for (int h = 0; h < kNumHandles; ++h) {
    if (handles_[h].kind != HandleKind::kFree) continue;
    handles_[h] = HandleInfo{kind, std::move(peer_ip), peer_port, local_port};
    return h;
  }
  return std::nullopt;
}

void EmulatedController::CloseHandle(int h) {
  if (h < 0 || h >= kNumHandles || handles_[h].kind == HandleKind::kFree) return;
  if (watchdog_.running() && contour_active_ && contour_handle_ == h &&
      handles_[h].kind == HandleKind::kTcp) {
    TripWatchdog();
  }
  if (contour_handle_ == h) contour_handle_ = -1;
  handles_[h] = HandleInfo{};
  record_period_samples_[h] = 0;
  downloading_[h] = false;
  download_lines_[h].clear();
  if (unsolicited_handle_ == h) unsolicited_handle_ = -1;
}

std::vector<int> EmulatedController::TakeClosedHandles() {
  std::vector<int> closed;
  closed.swap(closed_handles_);
  return closed;
}

std::optional<double> EmulatedController::Variable(const std::string& name) const {
  const auto it = variables_.find(name);
  if (it == variables_.end()) return std::nullopt;
  return it->second;
}

GalilInputs EmulatedController::Inputs() const {
  return ReadGalilInputs(wiring_, plant_.model(), plant_.state(), plant_.Readings());
}

std::int64_t EmulatedController::Position(const GalilInputs& in, int axis) const {
  return in.motor_counts[axis] + axes_[axis].position_offset_counts;
}

std::int64_t EmulatedController::Reference(const GalilInputs& in, int axis) const {
  // A motor that is off has no position loop: its reference follows its position.
  return axes_[axis].motor_off ? Position(in, axis) : axes_[axis].reference_counts;
}

void EmulatedController::MotorOff(int axis) {
  if (contour_active_ && contour_axes_[axis]) EndContour(kStopContourStopped);
  Axis& a = axes_[axis];
  a.motor_off = true;
  a.command_v = 0;
  ResetFilter(a.servo);
}

void EmulatedController::ServoHere(int axis, const GalilInputs& in) {
  Axis& a = axes_[axis];
  a.reference_counts = Position(in, axis);
  a.motor_off = false;
  ResetFilter(a.servo);
}

void EmulatedController::MotorsOff() {
  for (int a = 0; a < kNumAxes; ++a) MotorOff(a);
}

void EmulatedController::EndContour(std::uint8_t stop_code) {
  if (!contour_active_) return;
  for (int a = 0; a < kNumAxes; ++a) {
    if (contour_axes_[a]) axes_[a].stop_code = stop_code;
  }
  contour_axes_.fill(false);
  contour_active_ = false;
  terminator_queued_ = false;
  contour_has_run_ = false;
  contour_handle_ = -1;
  contour_.Clear();
}

void EmulatedController::StopMotion(const std::array<bool, kNumAxes>& axes) {
  for (int a = 0; a < kNumAxes; ++a) {
    if (axes[a] && contour_active_ && contour_axes_[a]) EndContour(kStopByST);
  }
}

void EmulatedController::AbortMotion(bool abort_programs) {
  EndContour(kStopByAB);
  // Axes with off-on-error are turned off by AB (galil.md §2.2).
  for (int a = 0; a < kNumAxes; ++a) {
    if (axes_[a].off_on_error != 0) MotorOff(a);
  }
  if (abort_programs) watchdog_.Stop();
}

void EmulatedController::TripWatchdog() {
  EndContour(kStopByOffOnError);
  for (int a = 0; a < kNumAxes; ++a) {
    MotorOff(a);
    axes_[a].stop_code = kStopByOffOnError;
  }
  variables_["kwdtrip"] = 1;
  variables_["kwdtime"] = static_cast<double>(time_);
  if (variables_.contains("kwarm")) variables_["kwarm"] = 0;  // disarmed, as the link's program
}

std::optional<ErrorCode> EmulatedController::ValidateHand(double height_m) const {
  const plant::StartPose pose{height_m, variables_.at("kthigh"), variables_.at("kshank")};
  const plant::JointLimitParameters& lim = plant_.model().parameters.joint_limits;
  if (!std::isfinite(pose.torso_height_m) || !std::isfinite(pose.thigh_rad) ||
      !std::isfinite(pose.shank_rad) || pose.torso_height_m <= 0 ||
      pose.torso_height_m > plant::MaxHeldTorsoHeight(plant_.model()) ||
      pose.thigh_rad < lim.hip_min_rad || pose.thigh_rad > lim.hip_max_rad) {
    return ErrorCode::kNumberOutOfRange;
  }
  // theta_k = theta_s - theta_t (Eq. 2.4) within the knee's limits; the feet above ground.
  const double knee_rad = pose.shank_rad - pose.thigh_rad;
  if (knee_rad < lim.knee_min_rad || knee_rad > lim.knee_max_rad ||
      plant::LowestFootPointHeight(plant_.model(), pose) <= 0) {
    return ErrorCode::kNumberOutOfRange;
  }
  return std::nullopt;
}

void EmulatedController::HoldRobot(const plant::StartPose& pose) {
  plant_.Hold(pose);
  for (int a = 0; a < kNumAxes; ++a) {
    MotorOff(a);
    axes_[a].position_offset_counts = 0;  // the encoders read the held pose's motor angles
  }
  velocity_counts_s_.fill(0);
  have_last_position_ = false;
}

void EmulatedController::SetSampleTm(double tm) {
  tm_ = tm;
  plant_.SetSamplePeriod(sample_s());
}

std::uint16_t EmulatedController::AxisStatus(int axis) const {
  std::uint16_t status = 0;
  if (axes_[axis].motor_off) status |= kStatusMotorOff;
  if (contour_active_ && contour_axes_[axis]) status |= kStatusContour | kStatusMoving;
  return status;
}

std::vector<EmulatedController::RecordDelivery> EmulatedController::Sample() {
  const double dt = sample_s();
  const GalilInputs in = Inputs();
  // Velocity over the last sample (choice: TV's filter is not documented).
  for (int a = 0; a < kNumAxes; ++a) {
    const std::int64_t position = Position(in, a);
    velocity_counts_s_[a] =
        have_last_position_ ? static_cast<double>(position - last_position_counts_[a]) / dt : 0;
    last_position_counts_[a] = position;
  }
  have_last_position_ = true;

  // Starved: a running contour, once it has run a segment, with no point for this sample and
  // no terminator to end it (its reference stays where it is, galil.md §2.5).
  // The link's own #KWATCH arms itself with kwarm = 1 (galil/watchdog_program.cpp): once the
  // host has defined kwarm, only an armed watchdog counts.
  const auto armed = variables_.find("kwarm");
  const bool starved = contour_active_ && !contour_paused_ && !contour_.busy() &&
                       !terminator_queued_ && contour_has_run_ &&
                       (armed == variables_.end() || armed->second == 1);
  if (contour_active_ && !contour_paused_) {
    if (contour_.busy()) contour_has_run_ = true;
    const ContourBuffer::Step step = contour_.Advance(contour_dt_);
    for (int a = 0; a < kNumAxes; ++a) {
      if (contour_axes_[a]) axes_[a].reference_counts += step.increment_counts[a];
    }
    if (step.terminated) EndContour(kStopContourStopped);
  }

  const plant::AmplifierParameters& amplifier = plant_.model().parameters.amplifier;
  for (int a = 0; a < kNumAxes; ++a) {
    Axis& x = axes_[a];
    if (!x.motor_off) {
      const std::int64_t error = x.reference_counts - Position(in, a);
      const bool beyond_limit =
          x.error_limit_counts >= 0 && std::llabs(error) > x.error_limit_counts;
      if ((x.off_on_error & 1) != 0 && beyond_limit) {
        MotorOff(a);
        x.stop_code = kStopByOffOnError;
      } else {
        x.command_v = FilterVolts(x.gains, x.servo, error, dt);
      }
    }
    if (x.motor_off) {
      // No output: TK's allowance recovers as at zero volts.
      const double tl = x.gains.torque_limit_v;
      x.servo.peak_heat_v2s = std::max(0.0, x.servo.peak_heat_v2s - tl * tl * dt);
    }
    current_a_[a] = AmplifierCurrent(amplifier, x.servo.amplifier, x.command_v, dt);
  }
  std::array<double, plant::kNumActuators> motor_current{};
  for (int m = 0; m < plant::kNumMotors; ++m) motor_current[m] = current_a_[wiring_.motor_axis[m]];
  plant_.Advance(motor_current);

  ++time_;
  const auto limit = variables_.find("kwdog");
  if (watchdog_.Observe(starved,
                        limit == variables_.end() ? kDefaultStarvedSamples : limit->second)) {
    TripWatchdog();  // kwdtime: TIME after this sample
  }

  std::vector<RecordDelivery> deliveries;
  for (int h = 0; h < kNumHandles; ++h) {
    if (record_period_samples_[h] <= 0 || --record_countdown_[h] > 0) continue;
    record_countdown_[h] = record_period_samples_[h];
    if (deliveries.empty()) {
      deliveries.push_back({h, EncodeDataRecord(Record())});
    } else {
      deliveries.push_back({h, deliveries.front().record});
    }
  }
  return deliveries;
}

DataRecord EmulatedController::Record() const {
  const GalilInputs in = Inputs();
  DataRecord r;
  r.sample_number = static_cast<std::uint16_t>(time_ & 0xFFFFu);
  for (int i = 0; i < kNumDigitalInputs; ++i) {
    if (in.digital[i]) r.input_banks[0] |= static_cast<std::uint8_t>(1u << i);
  }
  for (int h = 0; h < kNumHandles; ++h) {
    r.handle_status[h] = handles_[h].kind == HandleKind::kTcp   ? kHandleStatusTcp
                         : handles_[h].kind == HandleKind::kUdp ? kHandleStatusUdp
                                                                : 0;
  }
  r.error_code = static_cast<std::uint8_t>(latched_error_);
  if (watchdog_.running()) r.thread_status = static_cast<std::uint8_t>(1u << watchdog_.thread());
  r.contour_segment_count = contour_.segments_completed();
  r.contour_buffer_free = static_cast<std::uint16_t>(contour_.free_slots());
  r.s_plane.buffer_free = kPlaneBufferFree;
  r.t_plane.buffer_free = kPlaneBufferFree;
  for (int a = 0; a < kNumAxes; ++a) {
    AxisRecord& x = r.axes[a];
    x.status = AxisStatus(a);
    x.switches = kSwitchesNoLimit;
    x.stop_code = axes_[a].stop_code;
    const std::int64_t position = Position(in, a);
    const std::int64_t reference = Reference(in, a);
    x.reference_counts = ToInt32(static_cast<double>(reference));
    x.motor_counts = ToInt32(static_cast<double>(position));
    x.position_error_counts = ToInt32(static_cast<double>(reference - position));
    x.aux_counts = ToInt32(static_cast<double>(in.aux_counts[a]));
    x.velocity_raw = ToInt32(velocity_counts_s_[a] * kVelocityRawPerCountPerSecond);
    x.torque_raw = ToInt32(axes_[a].command_v / kVoltsPerFilterUnit);
    x.analog_raw = AnalogInputRaw(in.analog_v[a]);
  }
  return r;
}

}  // namespace kurmet::galil::emu
