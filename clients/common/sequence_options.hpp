// Command-line options of the sequence kinds, made from each kind's fields
// (control/sequence_kind.hpp) for both kurmet-sim and kurmetctl: the same flags, defaults
// and help for a kind in both programs, and a new kind gets its command for free.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "control/sequence_kind.hpp"
#include "kurmet/v1/robot_service.pb.h"

namespace kurmet::clients {

/// One subcommand per kind: its spec (defaults until the options change them) and the
/// subcommand that fills it.
struct SequenceCommand {
  const control::SequenceKind* kind = nullptr;
  std::unique_ptr<control::SequenceSpec> spec;
  CLI::App* command = nullptr;
  // The file paths given to the options of string fields, by field name.
  std::shared_ptr<std::map<std::string, std::string>> files;
};

/// Adds a subcommand per registered kind to app, each with an option per spec field.
std::vector<SequenceCommand> AddSequenceCommands(CLI::App& app);

/// After parsing: the text of the files given to string fields' options into the spec; the
/// error ("--rulebase: cannot read FILE") or nullopt.
std::optional<std::string> ReadFileOptions(const SequenceCommand& command);

/// The parsed command's kind with only the options the user gave set in *proto (a server
/// fills the rest with its defaults, which are the same).
void GivenFieldsToProto(const SequenceCommand& command, v1::SequenceSpec* proto);

}  // namespace kurmet::clients
