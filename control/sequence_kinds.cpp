// The registry of sequence kinds: one line per kind.
#include <sstream>

#include "control/drop.hpp"
#include "control/hop_sequence.hpp"
#include "control/jump_sequence.hpp"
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
      {"jump", "jump",
       "The high jump of Chapter 5: primary and recovery jumps (Table 5.1) from a drop, the "
       "ground or hopping, one record streamed per hop",
       &Make<JumpSpec>, "jump_step"},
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

void CheckChoice(std::vector<std::string>& problems, std::string_view field,
                 const std::string& value, const std::vector<std::string>& allowed) {
  for (const std::string& a : allowed) {
    if (value == a) return;
  }
  std::string words;
  for (const std::string& a : allowed) words += (words.empty() ? "" : ", ") + a;
  problems.push_back(std::string(field) + ": \"" + value + "\" is not one of " + words);
}

void CheckRange(std::vector<std::string>& problems, std::string_view field, double value, double lo,
                double hi, std::string_view unit) {
  if (!(value >= lo && value <= hi)) problems.push_back(OutOfRange(field, value, lo, hi, unit));
}

}  // namespace kurmet::control
