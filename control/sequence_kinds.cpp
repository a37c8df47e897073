// The registry of sequence kinds: one line per kind.
#include <sstream>

#include "control/drop.hpp"
#include "control/hop_sequence.hpp"
#include "control/scripted_hop.hpp"
#include "control/sequence_kind.hpp"

namespace kurmet::control {
namespace {

template <class Spec>
std::unique_ptr<SequenceSpec> Make() {
  return std::make_unique<Spec>();
}

}  // namespace

const std::vector<SequenceKind>& SequenceKinds() {
  static const std::vector<SequenceKind> kinds = {
      {"drop", "drop", "Drop test of Sec. 2.5.2: torso held, legs posed, released at t = 0",
       &Make<DropSpec>},
      {"scripted_hop", "scripted-hop",
       "One hop with fixed thrusts (Table 3.2 timings): the plant's benchmark scenario",
       &Make<ScriptedHopSpec>},
      {"hop", "hop",
       "Fuzzy-controlled hopping along a profile (Sec. 4.3), one record streamed per hop",
       &Make<HopSpec>, "hop"},
  };
  return kinds;
}

const SequenceKind* FindSequenceKind(std::string_view name) {
  for (const SequenceKind& kind : SequenceKinds()) {
    if (name == kind.name) return &kind;
  }
  return nullptr;
}

std::string OutOfRange(std::string_view field, double value, double lo, double hi,
                       std::string_view unit) {
  std::ostringstream s;
  s << field << ": " << value << " is outside the allowed range [" << lo << ", " << hi << "] "
    << unit;
  return s.str();
}

void CheckRange(std::vector<std::string>& problems, std::string_view field, double value, double lo,
                double hi, std::string_view unit) {
  if (!(value >= lo && value <= hi)) problems.push_back(OutOfRange(field, value, lo, hi, unit));
}

}  // namespace kurmet::control
