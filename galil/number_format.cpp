#include "galil/number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace kurmet::galil {
namespace {

bool IsNumberSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}
bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}

std::string_view TrimNumberSpace(std::string_view text) {
  while (!text.empty() && IsNumberSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsNumberSpace(text.back())) text.remove_suffix(1);
  return text;
}

/// Text quoted for a message, cut short so that a message never repeats unbounded input.
std::string QuoteForMessage(std::string_view text) {
  constexpr std::size_t kMaxQuoted = 40;
  std::string out = "'";
  for (char c : text.substr(0, kMaxQuoted)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      out += c;
    } else {
      static constexpr char kHex[] = "0123456789ABCDEF";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    }
  }
  out += text.size() > kMaxQuoted ? "'..." : "'";
  return out;
}

std::string RangeMessageText(const plant::Range& range) {
  return "[" + FormatGalilNumber(range.min, kMaxGalilDecimals) + ", " +
         FormatGalilNumber(range.max, kMaxGalilDecimals) + "]";
}

/// Why the controller would not take value as spec's argument, if it would not.
std::optional<std::string> ArgumentProblem(double value, const ArgumentSpec& spec) {
  if (std::isfinite(value) && value >= spec.range.min && value <= spec.range.max) {
    if (spec.decimals == 0 && value != std::trunc(value)) {
      // The shortest text that reads back as value ("1.4", "1.000000000001"), so that a
      // fraction too small for four decimals still shows.
      char text[32];
      const auto written = std::to_chars(text, text + sizeof text, value);
      return std::string(text, written.ptr) + " is not an integer, allowed range " +
             RangeMessageText(spec.range);
    }
    return std::nullopt;
  }
  std::string shown;
  if (std::isfinite(value) && std::abs(value) <= kMaxGalilMagnitude) {
    shown = FormatGalilNumber(value, kMaxGalilDecimals);
  } else {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", value);
    shown = text;
  }
  return shown + " is outside the allowed range " + RangeMessageText(spec.range);
}

}  // namespace

Result<double> ParseGalilNumber(std::string_view text) {
  const std::string_view t = TrimNumberSpace(text);
  std::size_t i = 0;
  bool negative = false;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) negative = t[i++] == '-';
  const std::size_t body = i;
  std::size_t digits = 0;
  auto skip_digits = [&] {
    for (; i < t.size() && IsDigit(t[i]); ++i) ++digits;
  };
  skip_digits();
  if (i < t.size() && t[i] == '.') {
    ++i;
    skip_digits();
  }
  if (digits == 0 || i != t.size()) {
    return Result<double>::Problem(QuoteForMessage(text) + " is not a Galil number");
  }
  // from_chars reads the unsigned body ("12", "1.0000", ".5", "5."); the sign is applied here
  // because from_chars does not accept a '+'.
  double magnitude = 0;
  const auto [end, error] = std::from_chars(t.data() + body, t.data() + t.size(), magnitude);
  if (error != std::errc() || end != t.data() + t.size() || !(magnitude <= kMaxGalilMagnitude)) {
    return Result<double>::Problem(QuoteForMessage(text) + " is outside Galil's number range");
  }
  return negative ? -magnitude : magnitude;
}

Result<std::int64_t> ParseGalilInteger(std::string_view text) {
  const Result<double> number = ParseGalilNumber(text);
  if (!number.ok()) return Result<std::int64_t>::Problem(number.problem());
  if (number.value() != std::trunc(number.value())) {
    return Result<std::int64_t>::Problem(QuoteForMessage(text) + " is not a whole number");
  }
  return static_cast<std::int64_t>(number.value());
}

Result<std::vector<double>> ParseGalilNumbers(std::string_view text) {
  using R = Result<std::vector<double>>;
  std::vector<double> values;
  std::size_t i = 0;
  auto skip_space = [&] {
    while (i < text.size() && IsNumberSpace(text[i])) ++i;
  };
  skip_space();
  if (i == text.size()) return R::Problem(QuoteForMessage(text) + " holds no number");
  while (true) {
    // One field: everything up to the next separator.
    const std::size_t start = i;
    while (i < text.size() && text[i] != ',' && !IsNumberSpace(text[i])) ++i;
    if (i == start) {
      return R::Problem(QuoteForMessage(text) + ": empty field " + std::to_string(values.size()));
    }
    const Result<double> number = ParseGalilNumber(text.substr(start, i - start));
    if (!number.ok()) {
      return R::Problem("field " + std::to_string(values.size()) + ": " + number.problem());
    }
    values.push_back(number.value());
    skip_space();
    if (i == text.size()) return values;
    if (text[i] == ',') {
      ++i;
      skip_space();
      if (i == text.size()) {
        return R::Problem(QuoteForMessage(text) + ": empty field " + std::to_string(values.size()));
      }
    }
  }
}

std::string FormatGalilNumber(double value, int decimals) {
  std::int64_t scale = 1;
  for (int d = 0; d < decimals; ++d) scale *= 10;
  // At most 2^31 * 10^4 in magnitude: exact in an int64.
  const std::int64_t scaled = std::llround(value * static_cast<double>(scale));
  const std::int64_t magnitude = std::llabs(scaled);
  std::string out = scaled < 0 ? "-" : "";
  out += std::to_string(magnitude / scale);
  std::int64_t fraction = magnitude % scale;
  if (fraction != 0) {
    int width = decimals;
    while (fraction % 10 == 0) fraction /= 10, --width;
    const std::string digits = std::to_string(fraction);
    out += "." + std::string(static_cast<std::size_t>(width) - digits.size(), '0') + digits;
  }
  return out;
}

Result<std::string> FormatArgument(double value, const ArgumentSpec& spec) {
  if (auto problem = ArgumentProblem(value, spec)) {
    return Result<std::string>::Problem(std::string(spec.command) + ": " + *problem);
  }
  return FormatGalilNumber(value, spec.decimals);
}

Result<std::string> FormatAxisCommand(const ArgumentSpec& spec, std::span<const double> per_axis) {
  std::string line(spec.command);
  for (std::size_t axis = 0; axis < per_axis.size(); ++axis) {
    if (auto problem = ArgumentProblem(per_axis[axis], spec)) {
      return Result<std::string>::Problem(std::string(spec.command) + " axis " +
                                          static_cast<char>('A' + axis) + ": " + *problem);
    }
    line += axis == 0 ? ' ' : ',';
    line += FormatGalilNumber(per_axis[axis], spec.decimals);
  }
  return line;
}

}  // namespace kurmet::galil
