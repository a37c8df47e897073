#include "galil/emu/command_syntax.hpp"

#include <cctype>

#include "galil/number_format.hpp"

namespace kurmet::galil::emu {
namespace {

bool IsUpper(char c) {
  return c >= 'A' && c <= 'Z';
}
bool IsAlpha(char c) {
  return IsUpper(c) || (c >= 'a' && c <= 'z');
}
bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}

}  // namespace

std::string_view Trim(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> SplitCommands(std::string_view line) {
  std::vector<std::string_view> parts;
  bool quoted = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i < line.size() && line[i] == '"') quoted = !quoted;
    if (i == line.size() || (line[i] == ';' && !quoted)) {
      parts.push_back(Trim(line.substr(start, i - start)));
      start = i + 1;
    }
  }
  return parts;
}

bool IsVariableName(std::string_view text) {
  if (text.empty() || text.size() > kMaxVariableNameChars || !IsAlpha(text[0])) return false;
  for (char c : text) {
    if (!IsAlpha(c) && !IsDigit(c)) return false;
  }
  return true;
}

std::optional<Command> ParseCommand(std::string_view text) {
  Command command;
  if (text.empty()) return command;
  if (text == kIdentityQuery) {
    command.kind = Command::Kind::kIdentity;
    return command;
  }
  const std::size_t equals = text.find('=');
  if (equals != std::string_view::npos) {
    const std::string_view name = text.substr(0, equals);
    const bool ih = name.size() >= 2 && name.substr(0, 2) == "IH";  // IHT=>-3: a command
    if (IsVariableName(name) && !ih) {
      command.arguments = std::string(Trim(text.substr(equals + 1)));
      if (name.size() == 3 && IsUpper(name[0]) && IsUpper(name[1]) && name[2] >= 'A' &&
          name[2] < 'A' + kNumAxes) {
        command.kind = Command::Kind::kAxisAssignment;
        command.name = std::string(name.substr(0, 2));
        command.axis = name[2] - 'A';
      } else {
        command.kind = Command::Kind::kVariable;
        command.name = std::string(name);
      }
      return command;
    }
  }
  if (text.size() < 2 || !IsUpper(text[0]) || !IsUpper(text[1])) return std::nullopt;
  command.kind = Command::Kind::kCommand;
  command.name = std::string(text.substr(0, 2));
  command.arguments = std::string(Trim(text.substr(2)));
  return command;
}

std::optional<ErrorCode> ParseFields(std::string_view arguments, std::size_t max_fields,
                                     std::vector<Field>* fields) {
  fields->clear();
  if (Trim(arguments).empty()) return std::nullopt;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= arguments.size(); ++i) {
    if (i < arguments.size() && arguments[i] != ',') continue;
    const std::string_view text = Trim(arguments.substr(start, i - start));
    start = i + 1;
    Field field;
    if (text == "?") {
      field.kind = Field::Kind::kQuery;
    } else if (!text.empty()) {
      const Result<double> number = ParseGalilNumber(text);
      if (!number.ok()) return ErrorCode::kNotAValidNumber;
      field.kind = Field::Kind::kValue;
      field.value = number.value();
    }
    fields->push_back(field);
    if (fields->size() > max_fields) return ErrorCode::kOperandError;
  }
  return std::nullopt;
}

std::optional<std::array<bool, kNumAxes>> ParseAxes(std::string_view arguments) {
  std::array<bool, kNumAxes> axes{};
  arguments = Trim(arguments);
  if (arguments.empty()) {
    axes.fill(true);
    return axes;
  }
  for (char c : arguments) {
    if (c < 'A' || c >= 'A' + kNumAxes || axes[c - 'A']) return std::nullopt;
    axes[c - 'A'] = true;
  }
  return axes;
}

}  // namespace kurmet::galil::emu
