#include "clients/common/sequence_output.hpp"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace kurmet::clients {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// The set field of the message's oneof "kind" (the kind's spec or result), or nullptr.
const Message* KindMessage(const Message& message) {
  const auto* oneof = message.GetDescriptor()->FindOneofByName("kind");
  const FieldDescriptor* set = message.GetReflection()->GetOneofFieldDescriptor(message, oneof);
  return set ? &message.GetReflection()->GetMessage(message, set) : nullptr;
}

// A singular scalar field's value as a number (bool: 0 or 1); nullopt for other fields.
std::optional<double> Scalar(const Message& message, const FieldDescriptor* f) {
  if (f->is_repeated()) return std::nullopt;
  const auto* r = message.GetReflection();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return r->GetDouble(message, f);
    case FieldDescriptor::CPPTYPE_INT32:
      return r->GetInt32(message, f);
    case FieldDescriptor::CPPTYPE_BOOL:
      return r->GetBool(message, f) ? 1.0 : 0.0;
    default:
      return std::nullopt;
  }
}

// The message's scalar fields, in declaration order: (name, value).
std::vector<std::pair<std::string, double>> Fields(const Message* message) {
  std::vector<std::pair<std::string, double>> fields;
  if (!message) return fields;
  for (int i = 0; i < message->GetDescriptor()->field_count(); ++i) {
    const FieldDescriptor* f = message->GetDescriptor()->field(i);
    if (auto v = Scalar(*message, f)) fields.emplace_back(f->name(), *v);
  }
  return fields;
}

// A spec's documents (a rulebase, jump parameters): given as files, too long to print.
bool IsDocument(const std::string& name) {
  return name.ends_with("_json") || name.ends_with("_yaml");
}

// A spec's fields to print, in declaration order: (name, value as text); numbers, flags
// (true / false) and words (the jump's launch), not documents.
std::vector<std::pair<std::string, std::string>> SpecItems(const Message* message) {
  std::vector<std::pair<std::string, std::string>> items;
  if (!message) return items;
  const auto* r = message->GetReflection();
  for (int i = 0; i < message->GetDescriptor()->field_count(); ++i) {
    const FieldDescriptor* f = message->GetDescriptor()->field(i);
    if (f->is_repeated() || IsDocument(f->name())) continue;
    std::ostringstream text;
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
      text << r->GetString(*message, f);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
      text << (r->GetBool(*message, f) ? "true" : "false");
    } else if (auto v = Scalar(*message, f)) {
      text << std::setprecision(6) << *v;
    } else {
      continue;
    }
    items.emplace_back(f->name(), text.str());
  }
  return items;
}

// The message's repeated message fields (a kind's step records, the hops).
std::vector<const FieldDescriptor*> RecordFields(const Message* message) {
  std::vector<const FieldDescriptor*> fields;
  if (!message) return fields;
  for (int i = 0; i < message->GetDescriptor()->field_count(); ++i) {
    const FieldDescriptor* f = message->GetDescriptor()->field(i);
    if (f->is_repeated() && f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) fields.push_back(f);
  }
  return fields;
}

// Every field of a message, recursively (NaN: null).
nlohmann::json MessageJson(const Message& message);

// "settled_torso_height_m" -> ("settled torso height", "m").
std::pair<std::string, std::string> LabelAndUnit(const std::string& name) {
  static const std::pair<const char*, const char*> kUnits[] = {
      {"_m_s", "m/s"}, {"_rad_s", "rad/s"}, {"_motor_rad", "rad (motor side)"},
      {"_deg", "deg"}, {"_rad", "rad"},     {"_m", "m"},
      {"_s", "s"},     {"_a", "A"},         {"_nm", "N m"},
      {"_j", "J"},     {"_w", "W"}};
  std::string label = name, unit;
  for (const auto& [suffix, u] : kUnits) {
    const std::string s = suffix;
    if (label.size() > s.size() && label.compare(label.size() - s.size(), s.size(), s) == 0) {
      label.erase(label.size() - s.size());
      unit = u;
      break;
    }
  }
  for (char& c : label) {
    if (c == '_') c = ' ';
  }
  return {label, unit};
}

nlohmann::json FieldJson(const Message& message, const FieldDescriptor* f, int i) {
  const auto* r = message.GetReflection();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return JsonNumber(i < 0 ? r->GetDouble(message, f) : r->GetRepeatedDouble(message, f, i));
    case FieldDescriptor::CPPTYPE_INT32:
      return i < 0 ? r->GetInt32(message, f) : r->GetRepeatedInt32(message, f, i);
    case FieldDescriptor::CPPTYPE_BOOL:
      return i < 0 ? r->GetBool(message, f) : r->GetRepeatedBool(message, f, i);
    case FieldDescriptor::CPPTYPE_STRING:
      return i < 0 ? r->GetString(message, f) : r->GetRepeatedString(message, f, i);
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return MessageJson(i < 0 ? r->GetMessage(message, f) : r->GetRepeatedMessage(message, f, i));
    default:
      return nullptr;
  }
}

nlohmann::json MessageJson(const Message& message) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < message.GetDescriptor()->field_count(); ++i) {
    const FieldDescriptor* f = message.GetDescriptor()->field(i);
    if (!f->is_repeated()) {
      j[f->name()] = FieldJson(message, f, -1);
      continue;
    }
    j[f->name()] = nlohmann::json::array();
    for (int k = 0; k < message.GetReflection()->FieldSize(message, f); ++k) {
      j[f->name()].push_back(FieldJson(message, f, k));
    }
  }
  return j;
}

// A column header from a field name: the label, shortened ("desired height" -> "des h").
std::string ColumnHeader(const std::string& name) {
  static const std::pair<const char*, const char*> kShort[] = {
      {"desired", "des"}, {"reference", "ref"}, {"velocity", "v"},  {"height", "h"},
      {"error", "err"},   {"thrust", "thr"},    {"current", "cur"}, {"bottom", "bot"},
      {"index", "hop"},   {"peak", "peak"},     {"thigh", "thigh"}, {"shank", "shank"},
      {"margin", "mrg"},  {"smallest", "min"},  {"at", ""}};
  std::istringstream words(LabelAndUnit(name).first);
  std::string header, word;
  while (words >> word) {
    for (const auto& [full, brief] : kShort) {
      if (word == full) word = brief;
    }
    if (!word.empty()) header += (header.empty() ? "" : " ") + word;
  }
  return header;
}

// Records as a table: a column per number, the set flags (bools) of a row in one column.
void PrintRecords(std::ostream& out, const Message& message, const FieldDescriptor* field) {
  const auto* r = message.GetReflection();
  const int rows = r->FieldSize(message, field);
  const auto* type = field->message_type();
  std::vector<const FieldDescriptor*> numbers, flags;
  for (int i = 0; i < type->field_count(); ++i) {
    const FieldDescriptor* f = type->field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
      flags.push_back(f);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE ||
               f->cpp_type() == FieldDescriptor::CPPTYPE_INT32 ||
               f->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
      numbers.push_back(f);  // a word (a jump step's role) is a column too
    }
  }
  std::vector<std::size_t> width;
  for (const FieldDescriptor* f : numbers) {
    // Numbers take 8 characters (-123.456); words up to 9 ("recovery" and a space).
    const std::size_t least = f->cpp_type() == FieldDescriptor::CPPTYPE_STRING ? 10 : 8;
    width.push_back(std::max<std::size_t>(least, ColumnHeader(f->name()).size() + 1));
  }
  out << LabelAndUnit(field->name()).first << " (" << rows << "):\n";
  for (std::size_t c = 0; c < numbers.size(); ++c) {
    out << std::setw(static_cast<int>(width[c])) << ColumnHeader(numbers[c]->name());
  }
  out << "  flags\n";
  for (std::size_t c = 0; c < numbers.size(); ++c) {
    const std::string unit = LabelAndUnit(numbers[c]->name()).second;
    out << std::setw(static_cast<int>(width[c]))
        << (unit.empty() ? "" : "(" + unit.substr(0, unit.find(' ')) + ")");
  }
  out << "\n";
  for (int i = 0; i < rows; ++i) {
    const Message& row = r->GetRepeatedMessage(message, field, i);
    for (std::size_t c = 0; c < numbers.size(); ++c) {
      out << std::setw(static_cast<int>(width[c]));
      if (numbers[c]->cpp_type() == FieldDescriptor::CPPTYPE_INT32) {
        out << row.GetReflection()->GetInt32(row, numbers[c]);
      } else if (numbers[c]->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
        out << row.GetReflection()->GetString(row, numbers[c]);
      } else {
        out << std::fixed << std::setprecision(3)
            << row.GetReflection()->GetDouble(row, numbers[c]);
      }
    }
    std::string set;
    for (const FieldDescriptor* f : flags) {
      if (row.GetReflection()->GetBool(row, f)) set += (set.empty() ? "" : ",") + f->name();
    }
    out << "  " << (set.empty() ? "-" : set) << "\n";
  }
}

template <class Events>
void PrintEvents(std::ostream& out, const Events& events) {
  out << "  event        t (s)   torso height (m)\n";
  for (const auto& e : events) {
    out << "  " << std::left << std::setw(10) << EventName(e.kind()) << std::right << std::setw(8)
        << std::setprecision(4) << e.t_s() << std::setw(13) << e.torso_height_m() << "\n";
  }
}

template <class Events>
nlohmann::json EventsJson(const Events& events) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : events) {
    j.push_back({{"kind", EventName(e.kind())},
                 {"t_s", JsonNumber(e.t_s())},
                 {"torso_height_m", JsonNumber(e.torso_height_m())}});
  }
  return j;
}

}  // namespace

nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::string EventName(v1::HopEventKind kind) {
  switch (kind) {
    case v1::HOP_EVENT_KIND_TOUCHDOWN:
      return "touchdown";
    case v1::HOP_EVENT_KIND_LIFTOFF:
      return "liftoff";
    case v1::HOP_EVENT_KIND_TOF:
      return "tof";
    default:
      return "unspecified";
  }
}

void PrintSequenceTable(std::ostream& out, const SequenceReport& r) {
  // The spec, "name value" pairs on lines of at most kSpecLineWidth characters.
  constexpr std::size_t kSpecLineWidth = 90;
  std::string spec, line;
  for (const auto& [name, value] : SpecItems(KindMessage(r.spec))) {
    std::ostringstream item;
    item << name << " " << value;
    if (!line.empty() && line.size() + 2 + item.str().size() > kSpecLineWidth) {
      spec += "  " + line + ",\n";
      line.clear();
    }
    line += (line.empty() ? "" : ", ") + item.str();
  }
  spec += "  " + line + "\n";
  out << r.kind << (r.operation.empty() ? "" : " " + r.operation) << ": " << std::fixed
      << std::setprecision(3) << r.result.duration_s() << " s";
  if (!r.result.integrator().empty()) out << " with integrator '" << r.result.integrator() << "'";
  out << "\n" << spec << "\n";
  const Message* result = KindMessage(r.result);
  const auto records = RecordFields(result);
  if (records.empty()) {
    PrintEvents(out, r.result.events());
  } else {
    // A kind with step records shows them instead of its many events (--json has both).
    out << r.result.events_size() << " events (--json lists them)\n";
  }
  out << "\n";
  for (const FieldDescriptor* f : records) {
    PrintRecords(out, *result, f);
    out << "\n";
  }
  const auto print_scalars = [&](const Message* message, const std::string& indent) {
    for (const auto& [name, value] : Fields(message)) {
      const auto [label, unit] = LabelAndUnit(name);
      const auto* f = message->GetDescriptor()->FindFieldByName(name);
      out << indent << label << ": ";
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_INT32) {
        out << static_cast<long>(value);
      } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
        out << (value != 0 ? "yes" : "no");
      } else {
        out << std::setprecision(4) << value;
      }
      out << (unit.empty() ? "" : " " + unit) << "\n";
    }
  };
  print_scalars(result, "");
  // Singular message fields (a summary) as their scalars under their name.
  for (int i = 0; result && i < result->GetDescriptor()->field_count(); ++i) {
    const FieldDescriptor* f = result->GetDescriptor()->field(i);
    if (f->is_repeated() || f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) continue;
    out << LabelAndUnit(f->name()).first << ":\n";
    print_scalars(&result->GetReflection()->GetMessage(*result, f), "  ");
  }
  if (r.has_true_events) {
    out << "\nthe same events from the ground truth (the simulator's state):\n";
    PrintEvents(out, r.true_events);
  }
  out.unsetf(std::ios::floatfield);
}

std::string SequenceJson(const SequenceReport& r) {
  nlohmann::json j;
  j["kind"] = r.kind;
  j["spec"] = nlohmann::json::object();
  if (const Message* spec = KindMessage(r.spec)) {
    // Every field but the documents a spec carries (a rulebase is given as a file).
    const nlohmann::json fields = MessageJson(*spec);
    for (const auto& [name, value] : fields.items()) {
      if (!IsDocument(name)) j["spec"][name] = value;
    }
  }
  j["events"] = EventsJson(r.result.events());
  j["duration_s"] = JsonNumber(r.result.duration_s());
  j["integrator"] = r.result.integrator();
  if (const Message* result = KindMessage(r.result)) {
    const nlohmann::json fields = MessageJson(*result);
    for (const auto& [name, value] : fields.items()) j[name] = value;
  }
  if (r.has_true_events) j["true_events"] = EventsJson(r.true_events);
  return j.dump(2);
}

}  // namespace kurmet::clients
