#include "clients/common/sequence_output.hpp"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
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

// The kind message's scalar fields, in declaration order: (name, value).
std::vector<std::pair<std::string, double>> Fields(const Message* message) {
  std::vector<std::pair<std::string, double>> fields;
  if (!message) return fields;
  const auto* reflection = message->GetReflection();
  for (int i = 0; i < message->GetDescriptor()->field_count(); ++i) {
    const FieldDescriptor* f = message->GetDescriptor()->field(i);
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
      fields.emplace_back(f->name(), reflection->GetDouble(*message, f));
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_BOOL) {
      fields.emplace_back(f->name(), reflection->GetBool(*message, f) ? 1.0 : 0.0);
    }
  }
  return fields;
}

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

nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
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
                 {"t_s", Number(e.t_s())},
                 {"torso_height_m", Number(e.torso_height_m())}});
  }
  return j;
}

}  // namespace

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
  for (const auto& [name, value] : Fields(KindMessage(r.spec))) {
    std::ostringstream item;
    item << std::setprecision(6) << name << " " << value;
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
  PrintEvents(out, r.result.events());
  out << "\n";
  for (const auto& [name, value] : Fields(KindMessage(r.result))) {
    const auto [label, unit] = LabelAndUnit(name);
    out << label << ": " << std::setprecision(4) << value << (unit.empty() ? "" : " " + unit)
        << "\n";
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
  for (const auto& [name, value] : Fields(KindMessage(r.spec))) j["spec"][name] = Number(value);
  j["events"] = EventsJson(r.result.events());
  j["duration_s"] = Number(r.result.duration_s());
  j["integrator"] = r.result.integrator();
  for (const auto& [name, value] : Fields(KindMessage(r.result))) j[name] = Number(value);
  if (r.has_true_events) j["true_events"] = EventsJson(r.true_events);
  return j.dump(2);
}

}  // namespace kurmet::clients
