#include "server/sequence_proto.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <set>

namespace kurmet::server {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

constexpr char kKindOneof[] = "kind";

FieldDescriptor::CppType CppTypeOf(const control::SpecField& field) {
  return std::holds_alternative<double*>(field.value) ? FieldDescriptor::CPPTYPE_DOUBLE
                                                      : FieldDescriptor::CPPTYPE_BOOL;
}

const FieldDescriptor* KindField(const Descriptor* message, const control::SequenceKind& kind) {
  return message->FindFieldByName(kind.name);
}

}  // namespace

std::optional<ServiceError> SpecFromProto(const v1::SequenceSpec& proto, ParsedSpec* parsed) {
  const auto* reflection = proto.GetReflection();
  const FieldDescriptor* set = reflection->GetOneofFieldDescriptor(
      proto, proto.GetDescriptor()->FindOneofByName(kKindOneof));
  if (!set) {
    std::string kinds;
    for (const auto& kind : control::SequenceKinds())
      kinds += (kinds.empty() ? "" : ", ") + std::string(kind.name);
    return InvalidField("spec", reason::kFieldOutOfRange,
                        "no sequence kind is set; set one of: " + kinds);
  }
  parsed->kind = control::FindSequenceKind(set->name());
  if (!parsed->kind) {
    return InvalidField("spec." + set->name(), reason::kFieldOutOfRange,
                        "this server does not run sequences of kind " + set->name());
  }
  parsed->spec = parsed->kind->make_spec();
  const Message& message = reflection->GetMessage(proto, set);
  const auto* fields = message.GetReflection();
  for (const control::SpecField& field : parsed->spec->Fields()) {
    const FieldDescriptor* f = message.GetDescriptor()->FindFieldByName(field.name);
    if (!f || !fields->HasField(message, f)) continue;
    if (auto* d = std::get_if<double*>(&field.value)) {
      **d = fields->GetDouble(message, f);
    } else {
      *std::get<bool*>(field.value) = fields->GetBool(message, f);
    }
  }
  return std::nullopt;
}

void SpecToProto(const control::SequenceKind& kind, control::SequenceSpec& spec,
                 v1::SequenceSpec* proto) {
  Message* message =
      proto->GetReflection()->MutableMessage(proto, KindField(proto->GetDescriptor(), kind));
  const auto* fields = message->GetReflection();
  for (const control::SpecField& field : spec.Fields()) {
    const FieldDescriptor* f = message->GetDescriptor()->FindFieldByName(field.name);
    if (auto* d = std::get_if<double*>(&field.value)) {
      fields->SetDouble(message, f, **d);
    } else {
      fields->SetBool(message, f, *std::get<bool*>(field.value));
    }
  }
}

v1::SequenceResult ResultToProto(const control::SequenceKind& kind, const control::RunResult& run,
                                 const control::SequenceController& controller,
                                 const std::string& integrator) {
  v1::SequenceResult result;
  for (const control::HopEvent& e : run.events) *result.add_events() = ToProto(e);
  result.set_duration_s(run.t_s);
  result.set_integrator(integrator);
  Message* message =
      result.GetReflection()->MutableMessage(&result, KindField(result.GetDescriptor(), kind));
  for (const control::ResultField& field : controller.Result()) {
    message->GetReflection()->SetDouble(
        message, message->GetDescriptor()->FindFieldByName(field.name), field.value);
  }
  return result;
}

std::optional<ServiceError> SpecProblems(const control::SequenceKind& kind,
                                         const std::vector<std::string>& problems) {
  std::vector<std::string> named;
  for (const std::string& problem : problems) {
    named.push_back("spec." + std::string(kind.name) + "." + problem);
  }
  return InvalidArgumentFromProblems(named);
}

v1::HopEvent ToProto(const control::HopEvent& event) {
  v1::HopEvent e;
  switch (event.kind) {
    case control::HopEvent::Kind::kTouchdown:
      e.set_kind(v1::HOP_EVENT_KIND_TOUCHDOWN);
      break;
    case control::HopEvent::Kind::kLiftoff:
      e.set_kind(v1::HOP_EVENT_KIND_LIFTOFF);
      break;
    case control::HopEvent::Kind::kTof:
      e.set_kind(v1::HOP_EVENT_KIND_TOF);
      break;
  }
  e.set_t_s(event.t_s);
  e.set_torso_height_m(event.torso_height_m);
  return e;
}

control::HopEvent FromProto(const v1::HopEvent& event) {
  control::HopEvent::Kind kind = control::HopEvent::Kind::kTof;
  if (event.kind() == v1::HOP_EVENT_KIND_TOUCHDOWN) kind = control::HopEvent::Kind::kTouchdown;
  if (event.kind() == v1::HOP_EVENT_KIND_LIFTOFF) kind = control::HopEvent::Kind::kLiftoff;
  return {kind, event.t_s(), event.torso_height_m()};
}

std::vector<std::string> CheckKindsAgainstProto() {
  std::vector<std::string> problems;
  const Descriptor* spec_message = v1::SequenceSpec::descriptor();
  const Descriptor* result_message = v1::SequenceResult::descriptor();
  std::set<std::string> registered;
  for (const control::SequenceKind& kind : control::SequenceKinds()) {
    registered.insert(kind.name);
    const FieldDescriptor* spec_field = KindField(spec_message, kind);
    const FieldDescriptor* result_field = KindField(result_message, kind);
    if (!spec_field || !spec_field->message_type() || !spec_field->containing_oneof()) {
      problems.push_back("kurmet.v1.SequenceSpec has no message field '" + std::string(kind.name) +
                         "' in its oneof kind");
      continue;
    }
    if (!result_field || !result_field->message_type() || !result_field->containing_oneof()) {
      problems.push_back("kurmet.v1.SequenceResult has no message field '" +
                         std::string(kind.name) + "' in its oneof kind");
      continue;
    }
    // The spec: the same fields by name and type, each with presence (unset = default).
    const auto spec = kind.make_spec();
    std::set<std::string> cpp_names;
    for (const control::SpecField& field : spec->Fields()) {
      cpp_names.insert(field.name);
      const FieldDescriptor* f = spec_field->message_type()->FindFieldByName(field.name);
      if (!f) {
        problems.push_back(spec_field->message_type()->full_name() + " lacks the field " +
                           field.name);
      } else if (f->cpp_type() != CppTypeOf(field) || !f->has_presence() || f->is_repeated()) {
        problems.push_back(f->full_name() + ": type differs from the C++ spec's (or no presence)");
      }
    }
    for (int i = 0; i < spec_field->message_type()->field_count(); ++i) {
      const std::string name = spec_field->message_type()->field(i)->name();
      if (!cpp_names.count(name)) {
        problems.push_back(spec_field->message_type()->full_name() + "." + name +
                           " has no field in the C++ spec of " + kind.name);
      }
    }
    // The result: doubles by name, both ways.
    const auto controller = spec->MakeController();
    std::set<std::string> result_names;
    for (const control::ResultField& field : controller->Result()) {
      result_names.insert(field.name);
      const FieldDescriptor* f = result_field->message_type()->FindFieldByName(field.name);
      if (!f || f->cpp_type() != FieldDescriptor::CPPTYPE_DOUBLE || f->is_repeated()) {
        problems.push_back(result_field->message_type()->full_name() + " lacks the double field " +
                           field.name);
      }
    }
    for (int i = 0; i < result_field->message_type()->field_count(); ++i) {
      const std::string name = result_field->message_type()->field(i)->name();
      if (!result_names.count(name)) {
        problems.push_back(result_field->message_type()->full_name() + "." + name +
                           " has no field in the C++ result of " + kind.name);
      }
    }
  }
  for (const Descriptor* message : {spec_message, result_message}) {
    const auto* oneof = message->FindOneofByName(kKindOneof);
    for (int i = 0; i < oneof->field_count(); ++i) {
      if (!registered.count(oneof->field(i)->name())) {
        problems.push_back(message->full_name() + "." + oneof->field(i)->name() +
                           " is not a registered sequence kind");
      }
    }
  }
  return problems;
}

}  // namespace kurmet::server
