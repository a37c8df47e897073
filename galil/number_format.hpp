// Galil numbers as text (galil.md §1.4, §2.3): the lenient reading of the numbers in
// replies and the exact writing of command arguments.
//
// Replies carry integers ("7, 14, 8, 20" from TP or KP ?) and fixed-point values with four
// decimals (" 2.5000" from MG), with leading spaces and ", " or " " between the numbers of
// a multi-axis or multi-operand reply. The controller keeps numbers as 32-bit integers with
// a fraction, so it reads at most four decimals and magnitudes below 2^31.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "galil/result.hpp"
#include "plant/parameter_range.hpp"

namespace kurmet::galil {

/// The largest magnitude of a Galil number (32-bit integer part, four decimals).
inline constexpr double kMaxGalilMagnitude = 2147483647.9999;
/// The most decimals the controller reads or writes.
inline constexpr int kMaxGalilDecimals = 4;

/// One number of a reply: optional spaces (and CR/LF), an optional sign, digits with an
/// optional fraction ("7", " 14", "-2000", "1.0000", " .5000"), optional trailing spaces.
/// No exponent, no inf or nan, nothing after the number; magnitude at most
/// kMaxGalilMagnitude.
Result<double> ParseGalilNumber(std::string_view text);

/// The same number, which must be whole ("1000", " 1000.0000"): TP, TD, QZ, _CM.
Result<std::int64_t> ParseGalilInteger(std::string_view text);

/// The numbers of a multi-axis or multi-operand reply, in order: separated by a comma with
/// optional spaces around it ("7, 14, 8, 20", "1.0000,5.0000") or by spaces alone (MG's
/// operands, " 1.0000 2.0000"). An empty field ("1,,2", a trailing comma) is a problem.
Result<std::vector<double>> ParseGalilNumbers(std::string_view text);

/// How a command argument is written: its command (for messages), the range the controller
/// accepts and the decimals it keeps (the controller then rounds to its own step, e.g. KP's
/// 1/8). An argument with 0 decimals takes integers only.
struct ArgumentSpec {
  std::string_view command;
  plant::Range range;
  int decimals;  // 0 to kMaxGalilDecimals
};

// The arguments the link sends (galil.md §2.3, §2.5).
inline constexpr ArgumentSpec kProportionalGainArg{"KP", {0.0, 1023.875}, 3};
inline constexpr ArgumentSpec kDerivativeGainArg{"KD", {0.0, 4095.875}, 3};
inline constexpr ArgumentSpec kIntegratorGainArg{"KI", {0.0, 255.0}, 3};
inline constexpr ArgumentSpec kTorqueLimitArg{"TL", {0.0, 9.998}, 4};
inline constexpr ArgumentSpec kPeakTorqueLimitArg{"TK", {0.0, 9.99}, 4};  // 0: no peak limit
inline constexpr ArgumentSpec kErrorLimitArg{"ER", {1.0, 2147483647.0}, 0};
/// 1: the motor is turned off when the position error exceeds ER (and on AB).
inline constexpr ArgumentSpec kOffOnErrorArg{"OE", {0.0, 3.0}, 0};
inline constexpr ArgumentSpec kContourTimeArg{"DT", {1.0, 8.0}, 0};
/// One contour segment's increment, counts per axis (DMC-18x6's documented range; the
/// DMC-40x0's was not found, galil.md §7).
inline constexpr ArgumentSpec kContourIncrementArg{"CD", {-32767.0, 32767.0}, 0};
inline constexpr ArgumentSpec kSampleTimeArg{"TM", {125.0, 20000.0}, 2};

/// value rounded to the nearest multiple of 10^-decimals and written without trailing zeros
/// ("12", "0.125", "-3.5", "0"); the value must be finite with a magnitude of at most
/// kMaxGalilMagnitude, and 0 <= decimals <= kMaxGalilDecimals.
std::string FormatGalilNumber(double value, int decimals);

/// The argument as the controller reads it (FormatGalilNumber with spec.decimals). A
/// non-finite value, one outside spec.range, or a fraction where spec takes integers only
/// (0 decimals), is a problem naming the command, the value and the range: "KP: 2000 is
/// outside the allowed range [0, 1023.875]", "DT: 1.4 is not an integer, allowed range [1, 8]".
Result<std::string> FormatArgument(double value, const ArgumentSpec& spec);

/// One argument per axis A, B, C, ... in order: "KP 12,14,16,20". Every argument is checked
/// as FormatArgument does; the problem also names the axis ("KP axis B: ...").
Result<std::string> FormatAxisCommand(const ArgumentSpec& spec, std::span<const double> per_axis);

}  // namespace kurmet::galil
