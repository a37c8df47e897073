// The operands MG reports and assignments read (galil.md §2.4): numbers, TIME, the
// controller's _ operands, @AN[n] / @IN[n] and variables.
#include <array>
#include <charconv>
#include <string>

#include "galil/emu/command_syntax.hpp"
#include "galil/emu/emulated_controller.hpp"
#include "galil/number_format.hpp"

namespace kurmet::galil::emu {
namespace {

/// Choice: the serial number MG _BN reports (EPICS reads it at connect, galil.md §4.1).
constexpr double kSerialNumber = 4040;

/// n of "[n]" after a prefix ("@AN[" ... "]"), when text is exactly that.
std::optional<int> Index(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size() + 2 || text.substr(0, prefix.size()) != prefix ||
      text.back() != ']') {
    return std::nullopt;
  }
  const std::string_view digits = text.substr(prefix.size(), text.size() - prefix.size() - 1);
  int n = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (error != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return n;
}

}  // namespace

std::optional<double> EmulatedController::Operand(std::string_view text) const {
  text = Trim(text);
  if (text.empty()) return std::nullopt;
  if (const Result<double> number = ParseGalilNumber(text); number.ok()) return number.value();
  if (text == "TIME" || text == "_TIME") return static_cast<double>(time_);
  if (text == "_CM") return contour_.free_slots();
  if (text == "_DT") return contour_paused_ ? -1 : contour_dt_;
  if (text == "_TM") return tm_;
  if (text == "_TC") return static_cast<double>(latched_error_);  // read without clearing
  if (text == "_BN") return kSerialNumber;
  if (const auto n = Index(text, "@AN["); n) {
    if (*n < 1 || *n > kNumAnalogInputs) return std::nullopt;
    return Inputs().analog_v[*n - 1];
  }
  if (const auto n = Index(text, "@IN["); n) {
    if (*n < 1 || *n > kNumDigitalInputs) return std::nullopt;
    return Inputs().digital[*n - 1] ? 1.0 : 0.0;
  }
  if (text.size() == 4 && text.substr(0, 3) == "_XQ" && text[3] >= '0' && text[3] <= '7') {
    // The running line of a thread, -1 when it runs nothing (#KWATCH: line 0).
    return watchdog_.running() && watchdog_.thread() == text[3] - '0' ? 0.0 : -1.0;
  }
  if (text.size() == 4 && text[0] == '_' && text[3] >= 'A' && text[3] < 'A' + kNumAxes) {
    const std::string_view name = text.substr(1, 2);
    const int a = text[3] - 'A';
    const Axis& x = axes_[a];
    if (name == "MO") return x.motor_off ? 1.0 : 0.0;
    if (name == "SC") return x.stop_code;
    if (name == "KP") return x.gains.kp;
    if (name == "KD") return x.gains.kd;
    if (name == "KI") return x.gains.ki;
    if (name == "TL") return x.gains.torque_limit_v;
    if (name == "TK") return x.gains.peak_torque_limit_v;
    if (name == "ER") return static_cast<double>(x.error_limit_counts);
    if (name == "OE") return x.off_on_error;
    if (name == "TT") return x.command_v;
    if (name == "TV") return velocity_counts_s_[a];
    const GalilInputs in = Inputs();
    if (name == "TP") return static_cast<double>(Position(in, a));
    if (name == "RP") return static_cast<double>(Reference(in, a));
    if (name == "TE") return static_cast<double>(Reference(in, a) - Position(in, a));
    if (name == "TD") return static_cast<double>(in.aux_counts[a]);
    return std::nullopt;
  }
  if (IsVariableName(text)) {
    if (const auto it = variables_.find(std::string(text)); it != variables_.end()) {
      return it->second;
    }
  }
  return std::nullopt;
}

}  // namespace kurmet::galil::emu
