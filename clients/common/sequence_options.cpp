#include "clients/common/sequence_options.hpp"

#include <google/protobuf/descriptor.h>

#include <fstream>
#include <sstream>

#include "server/sequence_proto.hpp"

namespace kurmet::clients {

std::vector<SequenceCommand> AddSequenceCommands(CLI::App& app) {
  std::vector<SequenceCommand> commands;
  for (const control::SequenceKind& kind : control::SequenceKinds()) {
    SequenceCommand c;
    c.kind = &kind;
    c.spec = kind.make_spec();
    c.command = app.add_subcommand(kind.command, kind.summary);
    c.files = std::make_shared<std::map<std::string, std::string>>();
    for (const control::SpecField& field : c.spec->Fields()) {
      if (!field.option) continue;
      const std::string flag = std::string("--") + field.option;
      if (auto* d = std::get_if<double*>(&field.value)) {
        c.command->add_option(flag, **d, field.help)->capture_default_str();
      } else if (auto* b = std::get_if<bool*>(&field.value)) {
        c.command->add_flag(flag, **b, field.help);
      } else if (auto* i = std::get_if<int*>(&field.value)) {
        c.command->add_option(flag, **i, field.help)->capture_default_str();
      } else if (std::holds_alternative<std::string*>(field.value)) {
        // A string field's option names the file that holds its text.
        c.command->add_option(flag, (*c.files)[field.name], field.help)->type_name("FILE");
      } else if (auto* choice = std::get_if<control::SpecChoice>(&field.value)) {
        c.command->add_option(flag, *choice->value, field.help)
            ->check(CLI::IsMember(choice->allowed))
            ->capture_default_str();
      }
    }
    commands.push_back(std::move(c));
  }
  return commands;
}

std::optional<std::string> ReadFileOptions(const SequenceCommand& c) {
  for (const control::SpecField& field : c.spec->Fields()) {
    auto* text = std::get_if<std::string*>(&field.value);
    if (!text || !field.option || c.command->count(std::string("--") + field.option) == 0) {
      continue;
    }
    const std::string& path = c.files->at(field.name);
    std::ifstream in(path, std::ios::binary);
    std::ostringstream contents;
    if (!in || !(contents << in.rdbuf())) {
      return "--" + std::string(field.option) + ": cannot read " + path;
    }
    **text = contents.str();
  }
  return std::nullopt;
}

void GivenFieldsToProto(const SequenceCommand& c, v1::SequenceSpec* proto) {
  // Every field, then cleared again unless the user gave it: an option on the command line,
  // or (fields without an option, filled by the program from its files) a non-empty value.
  server::SpecToProto(*c.kind, *c.spec, proto);
  auto* message = proto->GetReflection()->MutableMessage(
      proto, proto->GetDescriptor()->FindFieldByName(c.kind->name));
  const auto* reflection = message->GetReflection();
  for (const control::SpecField& field : c.spec->Fields()) {
    const google::protobuf::FieldDescriptor* f =
        message->GetDescriptor()->FindFieldByName(field.name);
    if (!f) continue;
    bool given = false;
    if (field.option) {
      given = c.command->count(std::string("--") + field.option) > 0;
    } else if (auto* text = std::get_if<std::string*>(&field.value)) {
      given = !(*text)->empty();
    } else {
      given = std::holds_alternative<control::SpecList>(field.value);  // empty when not given
    }
    if (!given) reflection->ClearField(message, f);
  }
}

}  // namespace kurmet::clients
