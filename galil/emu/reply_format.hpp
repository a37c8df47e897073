// How the emulator writes numbers in its replies (galil.md §1.4; the exact whitespace of a
// DMC-4040 is UNVERIFIED, §7, so the emulator exercises what clients must accept): MG values
// with four decimals (VF 10.4) and a leading space when non-negative; interrogation reports
// (TP, TE, ...) as integers (PF 10.0) with a leading space on a non-negative first value;
// settings queries (KP ?, ...) as the controller keeps them; several values of one reply
// separated by ", ".
#pragma once

#include <string>
#include <vector>

namespace kurmet::galil::emu {

/// MG's format: " 2.5000", "-0.5000", " 0.0000" (never "-0.0000").
std::string FormatMgValue(double value);
/// Several MG operands on one line: each FormatMgValue (text as it is), a space before a
/// negative value that is not the first: " 1.0000 2.0000", " 1.0000 -2.0000".
std::string JoinMgValues(const std::vector<std::string>& values);

/// Integer reports: " 1000, -2000, 0, 0" (values rounded to integers).
std::string FormatIntegerReport(const std::vector<double>& values);
/// Settings with at most `decimals` decimals and no trailing zeros: "61.75, 12, 8".
std::string FormatSettingReport(const std::vector<double>& values, int decimals);
/// Settings with exactly four decimals: "6.0000, 9.9900".
std::string FormatFixedReport(const std::vector<double>& values);

}  // namespace kurmet::galil::emu
