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

const FieldDescriptor* KindField(const Descriptor* message, const control::SequenceKind& kind) {
  return message->FindFieldByName(kind.name);
}

// Spec fields <-> a message, recursively through lists; fields the message lacks are skipped
// (CheckKindsAgainstProto refuses such a service at start).
void SpecFromMessage(const Message& message, const std::vector<control::SpecField>& fields) {
  const auto* r = message.GetReflection();
  for (const control::SpecField& field : fields) {
    const FieldDescriptor* f = message.GetDescriptor()->FindFieldByName(field.name);
    if (!f) continue;
    if (const auto* list = std::get_if<control::SpecList>(&field.value)) {
      if (!f->is_repeated() || f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) continue;
      const int n = r->FieldSize(message, f);
      if (n == 0) continue;  // unset: the default list
      list->resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) {
        SpecFromMessage(r->GetRepeatedMessage(message, f, i), list->element(i));
      }
      continue;
    }
    if (f->is_repeated() || !r->HasField(message, f)) continue;
    if (auto* d = std::get_if<double*>(&field.value)) {
      **d = r->GetDouble(message, f);
    } else if (auto* b = std::get_if<bool*>(&field.value)) {
      **b = r->GetBool(message, f);
    } else if (auto* i = std::get_if<int*>(&field.value)) {
      **i = r->GetInt32(message, f);
    } else if (auto* t = std::get_if<std::string*>(&field.value)) {
      **t = r->GetString(message, f);
    } else if (auto* c = std::get_if<control::SpecChoice>(&field.value)) {
      *c->value = r->GetString(message, f);
    }
  }
}

void SpecToMessage(const std::vector<control::SpecField>& fields, Message* message) {
  const auto* r = message->GetReflection();
  for (const control::SpecField& field : fields) {
    const FieldDescriptor* f = message->GetDescriptor()->FindFieldByName(field.name);
    if (!f) continue;
    if (const auto* list = std::get_if<control::SpecList>(&field.value)) {
      r->ClearField(message, f);
      for (std::size_t i = 0; i < list->size(); ++i) {
        SpecToMessage(list->element(i), r->AddMessage(message, f));
      }
    } else if (auto* d = std::get_if<double*>(&field.value)) {
      r->SetDouble(message, f, **d);
    } else if (auto* b = std::get_if<bool*>(&field.value)) {
      r->SetBool(message, f, **b);
    } else if (auto* i = std::get_if<int*>(&field.value)) {
      r->SetInt32(message, f, **i);
    } else if (auto* t = std::get_if<std::string*>(&field.value)) {
      r->SetString(message, f, **t);
    } else if (auto* c = std::get_if<control::SpecChoice>(&field.value)) {
      r->SetString(message, f, *c->value);
    }
  }
}

void ResultToMessage(const std::vector<control::ResultField>& fields, Message* message) {
  const auto* r = message->GetReflection();
  for (const control::ResultField& field : fields) {
    const FieldDescriptor* f = message->GetDescriptor()->FindFieldByName(field.name);
    if (!f) continue;
    if (const auto* d = std::get_if<double>(&field.value)) {
      r->SetDouble(message, f, *d);
    } else if (const auto* i = std::get_if<int>(&field.value)) {
      r->SetInt32(message, f, *i);
    } else if (const auto* b = std::get_if<bool>(&field.value)) {
      r->SetBool(message, f, *b);
    } else if (const auto* t = std::get_if<std::string>(&field.value)) {
      r->SetString(message, f, *t);
    } else if (const auto* records = std::get_if<control::ResultRecords>(&field.value)) {
      if (f->is_repeated()) {
        for (const auto& row : records->rows) ResultToMessage(row, r->AddMessage(message, f));
      } else if (!records->rows.empty()) {
        ResultToMessage(records->rows.front(), r->MutableMessage(message, f));
      }
    }
  }
}

// What each alternative of the variants is in the proto.
FieldDescriptor::CppType CppTypeOf(const control::SpecField& field) {
  switch (field.value.index()) {
    case 0:
      return FieldDescriptor::CPPTYPE_DOUBLE;
    case 1:
      return FieldDescriptor::CPPTYPE_BOOL;
    case 2:
      return FieldDescriptor::CPPTYPE_INT32;
    case 3:
    case 5:  // a choice
      return FieldDescriptor::CPPTYPE_STRING;
    default:
      return FieldDescriptor::CPPTYPE_MESSAGE;
  }
}

FieldDescriptor::CppType CppTypeOf(const control::ResultField& field) {
  switch (field.value.index()) {
    case 0:
      return FieldDescriptor::CPPTYPE_DOUBLE;
    case 1:
      return FieldDescriptor::CPPTYPE_INT32;
    case 2:
      return FieldDescriptor::CPPTYPE_BOOL;
    case 3:
      return FieldDescriptor::CPPTYPE_STRING;
    default:
      return FieldDescriptor::CPPTYPE_MESSAGE;
  }
}

// Every field by name and type, both ways; scalars and strings with presence (unset: the
// default), lists repeated messages whose elements are checked the same way.
void CheckSpecFields(const Descriptor* message, const std::vector<control::SpecField>& fields,
                     std::vector<std::string>& problems) {
  std::set<std::string> names;
  for (const control::SpecField& field : fields) {
    names.insert(field.name);
    const FieldDescriptor* f = message->FindFieldByName(field.name);
    if (!f) {
      problems.push_back(message->full_name() + " lacks the field " + field.name);
      continue;
    }
    if (const auto* list = std::get_if<control::SpecList>(&field.value)) {
      if (!f->is_repeated() || f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
        problems.push_back(f->full_name() + ": not a repeated message, as the C++ spec's list");
        continue;
      }
      // One element appended for the look, then removed.
      const std::size_t n = list->size();
      list->resize(n + 1);
      CheckSpecFields(f->message_type(), list->element(n), problems);
      list->resize(n);
    } else if (f->cpp_type() != CppTypeOf(field) || !f->has_presence() || f->is_repeated()) {
      problems.push_back(f->full_name() + ": type differs from the C++ spec's (or no presence)");
    }
  }
  for (int i = 0; i < message->field_count(); ++i) {
    if (!names.count(message->field(i)->name())) {
      problems.push_back(message->field(i)->full_name() + " has no field in the C++ spec");
    }
  }
}

// Every result field by name and type, both ways. A message field is checked through its
// first row; a repeated one without rows only if it is the kind's step message (checked there).
void CheckResultFields(const Descriptor* message, const std::vector<control::ResultField>& fields,
                       const Descriptor* step_message, std::vector<std::string>& problems) {
  std::set<std::string> names;
  for (const control::ResultField& field : fields) {
    names.insert(field.name);
    const FieldDescriptor* f = message->FindFieldByName(field.name);
    if (!f || f->cpp_type() != CppTypeOf(field)) {
      problems.push_back(message->full_name() + " lacks the field " + field.name +
                         " of the C++ result's type");
      continue;
    }
    const auto* records = std::get_if<control::ResultRecords>(&field.value);
    if (!records && f->is_repeated()) {
      problems.push_back(f->full_name() + " is repeated; the C++ result's is not");
    } else if (records && !records->rows.empty()) {
      CheckResultFields(f->message_type(), records->rows.front(), step_message, problems);
    } else if (records && f->message_type() != step_message) {
      problems.push_back(f->full_name() + ": no rows to check and not the kind's step message");
    }
  }
  for (int i = 0; i < message->field_count(); ++i) {
    if (!names.count(message->field(i)->name())) {
      problems.push_back(message->field(i)->full_name() + " has no field in the C++ result");
    }
  }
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
  SpecFromMessage(reflection->GetMessage(proto, set), parsed->spec->Fields());
  return std::nullopt;
}

void SpecToProto(const control::SequenceKind& kind, control::SequenceSpec& spec,
                 v1::SequenceSpec* proto) {
  SpecToMessage(spec.Fields(), proto->GetReflection()->MutableMessage(
                                   proto, KindField(proto->GetDescriptor(), kind)));
}

v1::SequenceResult ResultToProto(const control::SequenceKind& kind, const control::RunResult& run,
                                 const control::SequenceController& controller,
                                 const std::string& integrator) {
  v1::SequenceResult result;
  for (const control::HopEvent& e : run.events) *result.add_events() = ToProto(e);
  result.set_duration_s(run.t_s);
  result.set_integrator(integrator);
  ResultToMessage(controller.Result(), result.GetReflection()->MutableMessage(
                                           &result, KindField(result.GetDescriptor(), kind)));
  return result;
}

v1::SequenceUpdate StepToProto(const control::SequenceKind& kind,
                               const std::vector<control::ResultField>& step) {
  v1::SequenceUpdate update;
  const FieldDescriptor* f =
      kind.step ? update.GetDescriptor()->FindFieldByName(kind.step) : nullptr;
  if (f) ResultToMessage(step, update.GetReflection()->MutableMessage(&update, f));
  return update;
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
    // The spec and the result: the same fields by name and type, both ways.
    const auto spec = kind.make_spec();
    CheckSpecFields(spec_field->message_type(), spec->Fields(), problems);
    const auto controller = spec->MakeController();
    const Descriptor* step_message = nullptr;
    if (kind.step) {
      const FieldDescriptor* step = v1::SequenceUpdate::descriptor()->FindFieldByName(kind.step);
      if (!step || !step->message_type() || !step->containing_oneof()) {
        problems.push_back("kurmet.v1.SequenceUpdate has no message field '" +
                           std::string(kind.step) + "' in its oneof update");
      } else {
        step_message = step->message_type();
        CheckResultFields(step_message, controller->StepFields(), nullptr, problems);
      }
    } else if (!controller->StepFields().empty()) {
      problems.push_back(std::string("kind ") + kind.name + " has step fields but no step name");
    }
    CheckResultFields(result_field->message_type(), controller->Result(), step_message, problems);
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
