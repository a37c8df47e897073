#include "galil/emu/reply_format.hpp"

#include <cmath>
#include <cstdio>

#include "galil/number_format.hpp"

namespace kurmet::galil::emu {
namespace {

/// The decimals of VF 10.4 and of the fixed-point settings (TL ?, galil.md §2.3).
constexpr int kFixedDecimals = 4;

/// value with four decimals, no sign for zero, clamped to the controller's magnitude.
std::string Fixed(double value) {
  if (!std::isfinite(value)) value = 0.0;
  value = std::fmax(-kMaxGalilMagnitude, std::fmin(kMaxGalilMagnitude, value));
  if (std::fabs(value) < 0.5e-4) value = 0.0;  // prints as 0.0000, so no "-0.0000"
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", kFixedDecimals, value);
  return text;
}

std::string Join(const std::vector<std::string>& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += ", ";
    out += parts[i];
  }
  return out;
}

}  // namespace

std::string FormatMgValue(double value) {
  std::string fixed = Fixed(value);
  if (fixed[0] != '-') fixed.insert(fixed.begin(), ' ');
  return fixed;
}

std::string JoinMgValues(const std::vector<std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0 && !values[i].empty() && values[i][0] == '-') out += ' ';
    out += values[i];
  }
  return out;
}

std::string FormatIntegerReport(const std::vector<double>& values) {
  std::vector<std::string> parts;
  for (double v : values) {
    const double rounded = std::isfinite(v) ? std::round(v) : 0.0;
    char text[32];
    std::snprintf(text, sizeof text, "%.0f", rounded == 0.0 ? 0.0 : rounded);
    parts.push_back(text);
  }
  std::string out = Join(parts);
  if (!out.empty() && out[0] != '-') out.insert(out.begin(), ' ');
  return out;
}

std::string FormatSettingReport(const std::vector<double>& values, int decimals) {
  std::vector<std::string> parts;
  for (double v : values) parts.push_back(FormatGalilNumber(v, decimals));
  return Join(parts);
}

std::string FormatFixedReport(const std::vector<double>& values) {
  std::vector<std::string> parts;
  for (double v : values) parts.push_back(Fixed(v));
  return Join(parts);
}

}  // namespace kurmet::galil::emu
