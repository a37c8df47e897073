#include "clients/common/sequence_options.hpp"

#include <google/protobuf/descriptor.h>

namespace kurmet::clients {

std::vector<SequenceCommand> AddSequenceCommands(CLI::App& app) {
  std::vector<SequenceCommand> commands;
  for (const control::SequenceKind& kind : control::SequenceKinds()) {
    SequenceCommand c;
    c.kind = &kind;
    c.spec = kind.make_spec();
    c.command = app.add_subcommand(kind.command, kind.summary);
    for (const control::SpecField& field : c.spec->Fields()) {
      if (!field.option) continue;
      const std::string flag = std::string("--") + field.option;
      if (auto* d = std::get_if<double*>(&field.value)) {
        c.command->add_option(flag, **d, field.help)->capture_default_str();
      } else {
        c.command->add_flag(flag, *std::get<bool*>(field.value), field.help);
      }
    }
    commands.push_back(std::move(c));
  }
  return commands;
}

void GivenFieldsToProto(const SequenceCommand& c, v1::SequenceSpec* proto) {
  using google::protobuf::FieldDescriptor;
  auto* message = proto->GetReflection()->MutableMessage(
      proto, proto->GetDescriptor()->FindFieldByName(c.kind->name));
  const auto* reflection = message->GetReflection();
  for (const control::SpecField& field : c.spec->Fields()) {
    if (!field.option || c.command->count(std::string("--") + field.option) == 0) continue;
    const FieldDescriptor* f = message->GetDescriptor()->FindFieldByName(field.name);
    if (auto* d = std::get_if<double*>(&field.value)) {
      reflection->SetDouble(message, f, **d);
    } else {
      reflection->SetBool(message, f, *std::get<bool*>(field.value));
    }
  }
}

}  // namespace kurmet::clients
