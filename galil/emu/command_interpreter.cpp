// The command subset of the emulated DMC-4040 (galil.md §2): EmulatedController::Execute and
// the commands it runs. Every rejected sub-command replies '?' and latches its error code
// (error_codes.hpp), which TC reads and clears.
#include <algorithm>
#include <cmath>
#include <string>

#include "galil/emu/command_syntax.hpp"
#include "galil/emu/emulated_controller.hpp"
#include "galil/emu/reply_format.hpp"
#include "galil/link_mapping.hpp"
#include "galil/number_format.hpp"

namespace kurmet::galil::emu {
namespace {

/// ^R^V's reply: a DMC4040, the emulator named in the revision's letters (case 9's shape:
/// "DMC4040 Rev [0-9.]+[a-z]*").
constexpr char kIdentity[] = "DMC4040 Rev 1.2emu";
/// QZ: axes, general, coordinated and axis-block bytes (galil.md §2.1).
constexpr char kQzReply[] = "4, 52, 26, 36";
/// Choice: the MAC address TH reports (Galil's OUI 00-50-4C, then "EMU").
constexpr char kMacAddress[] = "00-50-4C-45-4D-55";
/// DR n: at least 2 samples on the DMC-40x0 (galil.md §2.6); the most is UNKNOWN (§7),
/// choice: 30000 samples.
constexpr double kMinRecordPeriod_samples = 2;
constexpr double kMaxRecordPeriod_samples = 30000;
/// TM is kept in steps of 31.25 (the 1/32768 s clock, galil.md §2.3).
constexpr double kSampleTimeStep = 31.25;
/// Choice: the variables the emulator keeps (a DMC-40x0 has 510).
constexpr std::size_t kMaxVariables = 510;
/// KP and KD are kept in steps of 1/8 (galil.md §2.3).
constexpr double kGainStep = 0.125;
/// ER: -1 turns the error limit off (galil.md §2.3).
constexpr double kErrorLimitOff = -1;
/// AQ: the only analog range the emulator models, ±10 V (galil.md §2.4).
constexpr int kAnalogRangeBipolar10V = 2;
/// The program threads 0-7 (XQ, HX).
constexpr int kNumThreads = 8;

CommandOutcome Ok(std::string reply = ":") {
  return CommandOutcome{std::move(reply), std::nullopt};
}
CommandOutcome Fail(ErrorCode code) {
  return CommandOutcome{{}, code};
}
/// A reply with data: the text, CR LF, ':'.
CommandOutcome Data(const std::string& text) {
  return Ok(text + "\r\n:");
}

bool Within(const plant::Range& range, double v) {
  return v >= range.min && v <= range.max;
}

bool IsInteger(double v) {
  return std::isfinite(v) && v == std::floor(v);
}

char HandleLetter(int h) {
  return static_cast<char>('A' + h);
}

/// The address as TH writes it: dots as commas ("127,0,0,1").
std::string Commas(std::string ip) {
  std::replace(ip.begin(), ip.end(), '.', ',');
  return ip;
}

/// The settings KP, KD, KI, TL, TK, ER, OE: their ranges (number_format.hpp's argument specs,
/// the ones the link writes) and how their queries are written.
struct SettingSpec {
  const char* name;
  plant::Range range;
  enum class Report { kTrimmed, kFixed, kInteger } report;
};
constexpr SettingSpec kSettings[] = {
    {"KP", kProportionalGainArg.range, SettingSpec::Report::kTrimmed},
    {"KD", kDerivativeGainArg.range, SettingSpec::Report::kTrimmed},
    {"KI", kIntegratorGainArg.range, SettingSpec::Report::kTrimmed},
    {"TL", kTorqueLimitArg.range, SettingSpec::Report::kFixed},
    {"TK", kPeakTorqueLimitArg.range, SettingSpec::Report::kFixed},
    {"ER", kErrorLimitArg.range, SettingSpec::Report::kInteger},
    {"OE", kOffOnErrorArg.range, SettingSpec::Report::kInteger},
};

const SettingSpec* FindSetting(std::string_view name) {
  for (const SettingSpec& s : kSettings) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

bool InRange(const SettingSpec& spec, double v) {
  if (!std::isfinite(v)) return false;
  const std::string_view name = spec.name;
  if (name == "ER" && v == kErrorLimitOff) return true;
  if ((name == "ER" || name == "OE") && !IsInteger(v)) return false;
  return v >= spec.range.min && v <= spec.range.max;
}

}  // namespace

std::string EmulatedController::Execute(int handle, std::string_view line) {
  if (handle < 0 || handle >= kNumHandles || handles_[handle].kind == HandleKind::kFree) {
    return "?";
  }
  if (downloading_[handle]) {
    // DL: program lines until a line that is a backslash (galil.md §1.2); the end is
    // acknowledged with ':' (the DL line itself was too: two acknowledgements).
    std::string_view text = line;
    const bool last = !text.empty() && text.back() == kDownloadEnd[0];
    if (last) text.remove_suffix(1);
    if (!text.empty()) download_lines_[handle].emplace_back(text);
    if (!last) return "";
    program_.Replace(std::move(download_lines_[handle]));
    download_lines_[handle].clear();
    downloading_[handle] = false;
    return ":";
  }
  std::string reply;
  for (std::string_view text : SplitCommands(line)) {
    const std::optional<Command> command = ParseCommand(text);
    CommandOutcome outcome;
    if (!command) {
      outcome.error = ErrorCode::kUnrecognizedCommand;
    } else {
      outcome = Run(handle, *command);
    }
    if (outcome.error) {
      latched_error_ = *outcome.error;
      reply += '?';
    } else {
      reply += outcome.reply;
    }
    if (downloading_[handle]) break;  // the rest of the line is program text
  }
  return reply;
}

CommandOutcome EmulatedController::Run(int handle, const Command& command) {
  switch (command.kind) {
    case Command::Kind::kEmpty:
      return Ok();
    case Command::Kind::kIdentity:
      return Data(kIdentity);
    case Command::Kind::kVariable:
      return AssignVariable(command.name, command.arguments);
    case Command::Kind::kAxisAssignment:
      if (FindSetting(command.name) != nullptr) return AssignAxisSetting(command);
      return AssignVariable(command.name + static_cast<char>('A' + command.axis),
                            command.arguments);
    case Command::Kind::kCommand:
      return RunCommand(handle, command);
  }
  return Fail(ErrorCode::kUnrecognizedCommand);
}

CommandOutcome EmulatedController::RunCommand(int handle, const Command& command) {
  const std::string& name = command.name;
  const std::string_view args = command.arguments;
  if (name == "QZ") return args.empty() ? Data(kQzReply) : Fail(ErrorCode::kOperandError);
  if (name == "TC") return TellError(args);
  if (name == "WH")
    return args.empty() ? Data(std::string("IH") + HandleLetter(handle))
                        : Fail(ErrorCode::kOperandError);
  if (name == "TH") return TellHandles();
  if (name == "DR") return DataRecordRate(handle, args);
  if (name == "TM") return SampleTime(args);
  if (FindSetting(name) != nullptr) return AxisSettings(command);
  if (name == "MO" || name == "SH" || name == "ST") {
    const auto axes = ParseAxes(args);
    if (!axes) return Fail(ErrorCode::kOperandError);
    if (name == "ST") {
      StopMotion(*axes);
      return Ok();
    }
    const GalilInputs in = Inputs();
    for (int a = 0; a < kNumAxes; ++a) {
      if (!(*axes)[a]) continue;
      if (name == "MO") {
        MotorOff(a);
      } else {
        ServoHere(a, in);
      }
    }
    return Ok();
  }
  if (name == "AB") {
    // AB aborts motion and programs, AB 1 motion only (galil.md §2.2).
    if (args.empty() || args == "0") {
      AbortMotion(true);
    } else if (args == "1") {
      AbortMotion(false);
    } else {
      return Fail(ErrorCode::kNumberOutOfRange);
    }
    return Ok();
  }
  if (name == "CM") return ContourMode(handle, args);
  if (name == "DT") return ContourTime(args);
  if (name == "CD") return ContourData(handle, args);
  if (name == "QR") {
    // Bare QR only: the whole record, then ':' (galil.md §2.6).
    if (!args.empty()) return Fail(ErrorCode::kOperandError);
    const auto record = EncodeDataRecord(Record());
    return Ok(std::string(record.begin(), record.end()) + ":");
  }
  if (name == "TP" || name == "TE" || name == "TD" || name == "RP" || name == "SC" ||
      name == "TV" || name == "TT" || name == "TS") {
    return Interrogate(command);
  }
  if (name == "DP") {
    std::vector<Field> fields;
    if (const auto e = ParseFields(args, kNumAxes, &fields)) return Fail(*e);
    for (std::size_t a = 0; a < fields.size(); ++a) {
      if (fields[a].kind == Field::Kind::kQuery) return Fail(ErrorCode::kOperandError);
      if (fields[a].kind != Field::Kind::kValue) continue;
      if (!IsInteger(fields[a].value) || !Within(kPositionRange_counts, fields[a].value)) {
        return Fail(ErrorCode::kNumberOutOfRange);
      }
      if (contour_active_ && contour_axes_[a]) return Fail(ErrorCode::kNotValidWhenContouring);
    }
    // DP defines the position: encoder and reference both take the value (galil.md §6 case 14).
    const GalilInputs in = Inputs();
    for (std::size_t a = 0; a < fields.size(); ++a) {
      if (fields[a].kind != Field::Kind::kValue) continue;
      const auto value = static_cast<std::int64_t>(fields[a].value);
      axes_[a].position_offset_counts = value - in.motor_counts[a];
      axes_[a].reference_counts = value;
      ResetFilter(axes_[a].servo);
    }
    return Ok();
  }
  if (name == "MG") return Message(args);
  if (name == "IH") return HandleCommand(handle, args);
  if (name == "AQ") {
    std::vector<Field> fields;
    if (const auto e = ParseFields(args, 2, &fields)) return Fail(*e);
    if (fields.size() != 2 || fields[0].kind != Field::Kind::kValue ||
        fields[1].kind != Field::Kind::kValue) {
      return Fail(ErrorCode::kOperandError);
    }
    const double input = fields[0].value;
    if (!IsInteger(input) || input < 1 || input > kNumAnalogInputs ||
        fields[1].value != kAnalogRangeBipolar10V) {
      return Fail(ErrorCode::kNumberOutOfRange);
    }
    analog_range_[static_cast<std::size_t>(input) - 1] = kAnalogRangeBipolar10V;
    return Ok();
  }
  if (name == "CF") {
    // Where unsolicited output goes: CF I (or bare CF) the issuing handle, CF A-H a handle.
    if (args.empty() || args == "I") {
      unsolicited_handle_ = handle;
    } else if (args.size() == 1 && args[0] >= 'A' && args[0] < 'A' + kNumHandles) {
      unsolicited_handle_ = args[0] - 'A';
    } else {
      return Fail(ErrorCode::kOperandError);
    }
    return Ok();
  }
  if (name == "CW") {
    std::vector<Field> fields;
    if (const auto e = ParseFields(args, 2, &fields)) return Fail(*e);
    if (!fields.empty() && fields[0].kind == Field::Kind::kValue) {
      if (fields[0].value != 1 && fields[0].value != 2) return Fail(ErrorCode::kNumberOutOfRange);
      unsolicited_mode_ = static_cast<int>(fields[0].value);
    }
    return Ok();
  }
  if (name == "TB") {
    // Bit 7: a program runs; bit 5: contouring (galil.md §2.7).
    const int tb = (watchdog_.running() ? 1 << 7 : 0) | (contour_active_ ? 1 << 5 : 0);
    return Data(FormatIntegerReport({static_cast<double>(tb)}));
  }
  if (name == "HX") return HaltProgram(args);
  if (name == "DL") {
    if (!args.empty()) return Fail(ErrorCode::kOperandError);
    if (watchdog_.running()) return Fail(ErrorCode::kDownloadWhileRunning);
    downloading_[handle] = true;
    download_lines_[handle].clear();
    return Ok();
  }
  if (name == "XQ") return ExecuteProgram(args);
  return Fail(ErrorCode::kUnrecognizedCommand);
}

CommandOutcome EmulatedController::TellError(std::string_view args) {
  // TC / TC 0: the code; TC 1: the code and its text. Reading clears the latch (§1.5).
  if (!args.empty() && args != "0" && args != "1") return Fail(ErrorCode::kNumberOutOfRange);
  const ErrorCode code = latched_error_;
  latched_error_ = ErrorCode::kNone;
  std::string text = std::to_string(static_cast<int>(code));
  if (args == "1" && code != ErrorCode::kNone) {
    text += ' ';
    text += ErrorText(code);
  }
  return Data(text);
}

CommandOutcome EmulatedController::TellHandles() const {
  std::string text =
      "CONTROLLER IP ADDRESS " + Commas(controller_ip_) + " ETHERNET ADDRESS " + kMacAddress;
  for (int h = 0; h < kNumHandles; ++h) {
    const HandleInfo& info = handles_[h];
    text += "\r\nIH";
    text += HandleLetter(h);
    if (info.kind == HandleKind::kFree) {
      text += " AVAILABLE";
      continue;
    }
    text += info.kind == HandleKind::kTcp ? " TCP PORT " : " UDP PORT ";
    text += std::to_string(info.local_port) + " TO IP ADDRESS " + Commas(info.peer_ip) + " PORT " +
            std::to_string(info.peer_port);
  }
  return Data(text);
}

CommandOutcome EmulatedController::DataRecordRate(int handle, std::string_view args) {
  std::vector<Field> fields;
  if (const auto e = ParseFields(args, 2, &fields)) return Fail(*e);
  if (fields.empty() || fields[0].kind != Field::Kind::kValue) {
    return Fail(ErrorCode::kOperandError);
  }
  const double n = fields[0].value;
  if (!IsInteger(n) || (n != 0 && (n < kMinRecordPeriod_samples || n > kMaxRecordPeriod_samples))) {
    return Fail(ErrorCode::kNumberOutOfRange);
  }
  const bool has_target = fields.size() == 2 && fields[1].kind == Field::Kind::kValue;
  if (fields.size() == 2 && !has_target) return Fail(ErrorCode::kOperandError);
  int target = handle;
  if (has_target) {
    const double h = fields[1].value;
    if (!IsInteger(h) || h < 0 || h >= kNumHandles) return Fail(ErrorCode::kNumberOutOfRange);
    target = static_cast<int>(h);
  }
  if (n == 0) {
    // DR 0 stops every stream; DR 0,h only h's (choice: a DMC-4040 has one DR setting).
    if (has_target) {
      record_period_samples_[target] = 0;
    } else {
      record_period_samples_.fill(0);
    }
    return Ok();
  }
  if (handles_[target].kind == HandleKind::kFree) return Fail(ErrorCode::kClosedEthernetHandle);
  if (handles_[target].kind != HandleKind::kUdp) return Fail(ErrorCode::kHandleMustBeUdp);
  record_period_samples_[target] = static_cast<int>(n);
  record_countdown_[target] = static_cast<int>(n);
  return Ok();
}

CommandOutcome EmulatedController::SampleTime(std::string_view args) {
  if (args == "?") return Data(FormatSettingReport({tm_}, 2));
  const Result<double> tm = ParseGalilNumber(args);
  if (!tm.ok()) return Fail(ErrorCode::kNotAValidNumber);
  if (!Within(kSampleTimeArg.range, tm.value())) return Fail(ErrorCode::kNumberOutOfRange);
  SetSampleTm(std::round(tm.value() / kSampleTimeStep) * kSampleTimeStep);
  return Ok();
}

CommandOutcome EmulatedController::AxisSettings(const Command& command) {
  const SettingSpec& spec = *FindSetting(command.name);
  std::vector<Field> fields;
  if (const auto e = ParseFields(command.arguments, kNumAxes, &fields)) return Fail(*e);
  // All or nothing: every value in range before any is kept.
  for (const Field& f : fields) {
    if (f.kind == Field::Kind::kValue && !InRange(spec, f.value)) {
      return Fail(ErrorCode::kNumberOutOfRange);
    }
  }
  std::vector<double> queried;
  for (std::size_t a = 0; a < fields.size(); ++a) {
    Axis& x = axes_[a];
    double* setting = nullptr;
    double er = static_cast<double>(x.error_limit_counts);
    double oe = x.off_on_error;
    const std::string_view name = spec.name;
    if (name == "KP") setting = &x.gains.kp;
    if (name == "KD") setting = &x.gains.kd;
    if (name == "KI") setting = &x.gains.ki;
    if (name == "TL") setting = &x.gains.torque_limit_v;
    if (name == "TK") setting = &x.gains.peak_torque_limit_v;
    if (name == "ER") setting = &er;
    if (name == "OE") setting = &oe;
    if (fields[a].kind == Field::Kind::kQuery) queried.push_back(*setting);
    if (fields[a].kind != Field::Kind::kValue) continue;
    const bool stepped = name == "KP" || name == "KD";
    *setting = stepped ? std::round(fields[a].value / kGainStep) * kGainStep : fields[a].value;
    x.error_limit_counts = static_cast<std::int64_t>(er);
    x.off_on_error = static_cast<int>(oe);
  }
  if (queried.empty()) return Ok();
  switch (spec.report) {
    case SettingSpec::Report::kTrimmed:
      return Data(FormatSettingReport(queried, 3));
    case SettingSpec::Report::kFixed:
      return Data(FormatFixedReport(queried));
    case SettingSpec::Report::kInteger:
      break;
  }
  return Data(FormatSettingReport(queried, 0));
}

CommandOutcome EmulatedController::AssignAxisSetting(const Command& command) {
  // KPA=12 is KP 12 for axis A alone.
  std::string arguments(static_cast<std::size_t>(command.axis), ',');
  arguments += command.arguments;
  Command positional = command;
  positional.kind = Command::Kind::kCommand;
  positional.arguments = arguments;
  return AxisSettings(positional);
}

CommandOutcome EmulatedController::Interrogate(const Command& command) {
  const auto axes = ParseAxes(command.arguments);
  if (!axes) return Fail(ErrorCode::kOperandError);
  const GalilInputs in = Inputs();
  const std::string& name = command.name;
  std::vector<double> values;
  for (int a = 0; a < kNumAxes; ++a) {
    if (!(*axes)[a]) continue;
    const double position = static_cast<double>(Position(in, a));
    const double reference = static_cast<double>(Reference(in, a));
    if (name == "TP") values.push_back(position);
    if (name == "TE") values.push_back(reference - position);
    if (name == "TD") values.push_back(static_cast<double>(in.aux_counts[a]));
    if (name == "RP") values.push_back(reference);
    if (name == "SC") values.push_back(axes_[a].stop_code);
    if (name == "TV") values.push_back(velocity_counts_s_[a]);
    if (name == "TS") values.push_back(0x0C);  // the switches byte: no limit tripped
    if (name == "TT") values.push_back(axes_[a].command_v);
  }
  if (name == "TT") {
    std::vector<std::string> parts;
    for (double v : values) parts.push_back(FormatMgValue(v));
    std::string text;
    for (std::size_t i = 0; i < parts.size(); ++i) text += (i > 0 ? "," : "") + parts[i];
    return Data(text);
  }
  return Data(FormatIntegerReport(values));
}

CommandOutcome EmulatedController::Message(std::string_view args) {
  // Operands separated by commas outside "quoted text" (galil.md §2.4).
  std::vector<std::string> parts;
  bool quoted = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= args.size(); ++i) {
    if (i < args.size() && args[i] == '"') quoted = !quoted;
    if (i < args.size() && (args[i] != ',' || quoted)) continue;
    const std::string_view operand = Trim(args.substr(start, i - start));
    start = i + 1;
    if (operand.size() >= 2 && operand.front() == '"' && operand.back() == '"') {
      parts.emplace_back(operand.substr(1, operand.size() - 2));
      continue;
    }
    const std::optional<double> value = Operand(operand);
    if (!value) return Fail(ErrorCode::kUnrecognizedCommand);
    parts.push_back(FormatMgValue(*value));
  }
  if (quoted) return Fail(ErrorCode::kOperandError);
  return Data(JoinMgValues(parts));
}

CommandOutcome EmulatedController::AssignVariable(const std::string& name,
                                                  std::string_view value_text) {
  const std::optional<double> value = Operand(value_text);
  if (!value) return Fail(ErrorCode::kNotAValidNumber);
  if (!std::isfinite(*value)) return Fail(ErrorCode::kNumberOutOfRange);
  if (!variables_.contains(name) && variables_.size() >= kMaxVariables) {
    return Fail(ErrorCode::kTooManyVariables);
  }
  if (name == "khand") {
    // The virtual hand: > 0 holds the robot at that torso height, 0 lets go.
    if (*value < 0) return Fail(ErrorCode::kNumberOutOfRange);
    if (*value > 0) {
      if (const auto e = ValidateHand(*value)) return Fail(*e);
      HoldRobot(plant::StartPose{*value, variables_["kthigh"], variables_["kshank"]});
    } else {
      plant_.Release();
    }
  }
  variables_[name] = *value;
  return Ok();
}

CommandOutcome EmulatedController::ContourMode(int handle, std::string_view args) {
  if (args.empty()) return Fail(ErrorCode::kOperandError);
  const auto axes = ParseAxes(args);
  if (!axes) return Fail(ErrorCode::kOperandError);
  if (contour_active_) return Fail(ErrorCode::kNotValidWhenContouring);
  contour_.Clear();
  contour_axes_ = *axes;
  contour_active_ = true;
  terminator_queued_ = false;
  contour_has_run_ = false;
  contour_handle_ = handle;
  for (int a = 0; a < kNumAxes; ++a) {
    if (contour_axes_[a]) axes_[a].stop_code = kStopContourRunning;
  }
  return Ok();
}

CommandOutcome EmulatedController::ContourTime(std::string_view args) {
  if (args == "?") return Data(FormatIntegerReport({contour_paused_ ? -1.0 : contour_dt_}));
  const Result<double> n = ParseGalilNumber(args);
  if (!n.ok()) return Fail(ErrorCode::kNotAValidNumber);
  // DT -1 pauses (and pre-loads); DT 1-8 sets the segment time and resumes (galil.md §2.5).
  if (n.value() == -1) {
    contour_paused_ = true;
    return Ok();
  }
  if (!IsInteger(n.value()) || !Within(kContourTimeArg.range, n.value())) {
    return Fail(ErrorCode::kNumberOutOfRange);
  }
  contour_dt_ = static_cast<int>(n.value());
  contour_paused_ = false;
  return Ok();
}

CommandOutcome EmulatedController::ContourData(int /*handle*/, std::string_view args) {
  const std::size_t equals = args.find('=');
  std::vector<Field> fields;
  if (const auto e = ParseFields(args.substr(0, equals), kNumAxes, &fields)) return Fail(*e);
  ContourSegment segment;
  for (std::size_t a = 0; a < fields.size(); ++a) {
    if (fields[a].kind == Field::Kind::kQuery) return Fail(ErrorCode::kOperandError);
    if (fields[a].kind != Field::Kind::kValue) continue;
    const double v = fields[a].value;
    if (!IsInteger(v) || !Within(kContourIncrementArg.range, v)) {
      return Fail(ErrorCode::kNumberOutOfRange);
    }
    segment.increment_counts[a] = static_cast<std::int32_t>(v);
  }
  if (equals != std::string_view::npos) {
    const Result<double> m = ParseGalilNumber(args.substr(equals + 1));
    if (!m.ok()) return Fail(ErrorCode::kNotAValidNumber);
    if (!IsInteger(m.value()) || m.value() < 0 || m.value() > kContourTimeArg.range.max) {
      return Fail(ErrorCode::kNumberOutOfRange);
    }
    segment.dt = static_cast<int>(m.value());
    if (segment.dt == 0) {
      // =0 ends the contour, and only with zero data (galil.md §2.5).
      for (std::int32_t increment : segment.increment_counts) {
        if (increment != 0) return Fail(ErrorCode::kNumberOutOfRange);
      }
      segment.terminator = true;
    }
  }
  // Choice: the terminator with no contour in progress (ended by ST, AB, MO, an off-on-error
  // or the watchdog) has nothing to end and is accepted.
  if (segment.terminator && !contour_active_) return Ok();
  if (!contour_active_ || terminator_queued_) return Fail(ErrorCode::kNotValidWhenNotRunning);
  if (contour_.free_slots() <= 0) return Fail(ErrorCode::kSegmentBufferFull);
  if (segment.terminator) {
    terminator_queued_ = true;
  } else if (segment.dt > 0) {
    contour_dt_ = segment.dt;  // =m sets DT for this segment and the ones sent after it
  } else {
    segment.dt = contour_dt_;  // the DT in force when the segment is sent
  }
  contour_.Push(segment);
  return Ok();
}

CommandOutcome EmulatedController::HandleCommand(int handle, std::string_view args) {
  // IH<x>=>-n closes handles (galil.md §1.1): x a handle A-H, S the sender's own, T all but
  // the sender's; n = -1 UDP, -2 TCP, -3 both. Other IH forms are not emulated.
  if (args.size() < 4 || args.substr(1, 2) != "=>") return Fail(ErrorCode::kUnrecognizedCommand);
  const char which = args[0];
  const Result<double> n = ParseGalilNumber(args.substr(3));
  if (!n.ok()) return Fail(ErrorCode::kNotAValidNumber);
  if (n.value() != -1 && n.value() != -2 && n.value() != -3) {
    return Fail(ErrorCode::kNumberOutOfRange);
  }
  std::vector<int> targets;
  if (which == 'T') {
    for (int h = 0; h < kNumHandles; ++h) {
      if (h != handle) targets.push_back(h);
    }
  } else if (which == 'S') {
    targets.push_back(handle);
  } else if (which >= 'A' && which < 'A' + kNumHandles) {
    targets.push_back(which - 'A');
  } else {
    return Fail(ErrorCode::kOperandError);
  }
  for (int h : targets) {
    const HandleKind kind = handles_[h].kind;
    const bool match = kind != HandleKind::kFree &&
                       (n.value() == -3 || (n.value() == -1 && kind == HandleKind::kUdp) ||
                        (n.value() == -2 && kind == HandleKind::kTcp));
    if (!match) continue;
    CloseHandle(h);
    closed_handles_.push_back(h);
  }
  return Ok();
}

CommandOutcome EmulatedController::ExecuteProgram(std::string_view args) {
  // XQ #label[,thread]. Only #KWATCH runs (natively); another label of the downloaded
  // program is accepted and runs nothing; a label it does not have is rejected.
  const std::size_t comma = args.find(',');
  const std::string_view label = Trim(args.substr(0, comma));
  int thread = 0;
  if (comma != std::string_view::npos) {
    const Result<double> t = ParseGalilNumber(args.substr(comma + 1));
    if (!t.ok()) return Fail(ErrorCode::kNotAValidNumber);
    if (!IsInteger(t.value()) || t.value() < 0 || t.value() >= kNumThreads) {
      return Fail(ErrorCode::kNumberOutOfRange);
    }
    thread = static_cast<int>(t.value());
  }
  if (!program_.HasLabel(label)) return Fail(ErrorCode::kUndefinedLabel);
  if (label == kWatchdogLabel) {
    // The program's variables: the trip flag and time cleared, kwdog at its default unless
    // the host set it.
    watchdog_.Start(thread);
    variables_["kwdtrip"] = 0;
    variables_["kwdtime"] = 0;
    variables_.try_emplace("kwdog", kDefaultStarvedSamples);
  }
  return Ok();
}

CommandOutcome EmulatedController::HaltProgram(std::string_view args) {
  if (args.empty()) {
    watchdog_.Stop();
    return Ok();
  }
  const Result<double> t = ParseGalilNumber(args);
  if (!t.ok()) return Fail(ErrorCode::kNotAValidNumber);
  if (!IsInteger(t.value()) || t.value() < 0 || t.value() >= kNumThreads) {
    return Fail(ErrorCode::kNumberOutOfRange);
  }
  if (watchdog_.running() && watchdog_.thread() == static_cast<int>(t.value())) watchdog_.Stop();
  return Ok();
}

}  // namespace kurmet::galil::emu
