// The syntax of a DMC command line (galil.md §1.2): sub-commands separated by ';' (outside
// "quoted text"), each an upper-case two-letter command and its arguments ("SH ABCD", "TPA",
// "KP 12,,8", "KP ?,?,?,?", "CD 1,2,3,4=1"), an axis assignment ("KPA=12"), a variable
// assignment ("kwdog=4", "CD0=0": the space after CD matters, galil.md §2.5), or ^R^V.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "galil/data_record.hpp"
#include "galil/emu/error_codes.hpp"

namespace kurmet::galil::emu {

/// ^R^V: the identity query (bytes 0x12 0x16, galil.md §2.1).
inline constexpr std::string_view kIdentityQuery = "\x12\x16";
/// The longest variable name (galil.md: DMC variable names are up to 8 characters).
inline constexpr std::size_t kMaxVariableNameChars = 8;

/// The sub-commands of a line, split at every ';' that is not inside double quotes, each
/// without its surrounding spaces.
std::vector<std::string_view> SplitCommands(std::string_view line);

struct Command {
  enum class Kind {
    kEmpty,           // nothing: ':' as for a bare CR
    kIdentity,        // ^R^V
    kCommand,         // name: two upper-case letters; arguments: the rest, leading spaces off
    kAxisAssignment,  // "KPA=12": name "KP", axis 0, arguments "12"
    kVariable,        // "name=value": name, arguments the value text
  };
  Kind kind = Kind::kEmpty;
  std::string name;
  int axis = 0;
  std::string arguments;
};

/// The command of one sub-command; nullopt when it is none of the above (lower case, a
/// stray character: TC 1).
std::optional<Command> ParseCommand(std::string_view text);

/// Whether text is a variable name: a letter, then letters and digits, up to
/// kMaxVariableNameChars.
bool IsVariableName(std::string_view text);

/// One comma-separated field of a setting command.
struct Field {
  enum class Kind { kEmpty, kQuery, kValue };
  Kind kind = Kind::kEmpty;
  double value = 0;
};

/// The fields of "12,,8" / "?,?,?,?" / "" (none); at most max_fields (else kOperandError),
/// each empty, '?' or a number (else kNotAValidNumber).
std::optional<ErrorCode> ParseFields(std::string_view arguments, std::size_t max_fields,
                                     std::vector<Field>* fields);

/// The axes of "ABCD", "A", "" (all); letters A-D only, each once (else nullopt).
std::optional<std::array<bool, kNumAxes>> ParseAxes(std::string_view arguments);

/// text without leading and trailing spaces.
std::string_view Trim(std::string_view text);

}  // namespace kurmet::galil::emu
