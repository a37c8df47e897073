// How both programs print a sequence's outcome, for every kind alike: a readable table, or
// JSON (--json). kurmet-sim and kurmetctl hand it the same messages, so they print the same.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "kurmet/v1/robot_service.pb.h"

namespace kurmet::clients {

struct SequenceReport {
  std::string kind;       // "drop": the SequenceSpec field
  std::string operation;  // "operations/drop-1"; empty when run in-process by kurmet-sim
  v1::SequenceSpec spec;  // as run: every field resolved
  v1::SequenceResult result;
  // kurmet-sim --truth only: the same events detected from the simulator's state.
  std::vector<v1::HopEvent> true_events;
  bool has_true_events = false;
};

/// The table: a header naming the kind, the operation, the robot time, the integrator and
/// the spec; the events; then every result field of the kind with its unit (and the ground
/// truth's events, when the report has them).
void PrintSequenceTable(std::ostream& out, const SequenceReport& report);

/// {"kind", "spec": {...}, "events": [{"kind", "t_s", "torso_height_m"}], "duration_s",
/// "integrator", then the kind's result fields, and "true_events" when the report has
/// them}: one document for every kind (NaN: null).
std::string SequenceJson(const SequenceReport& report);

/// A number for a JSON document: NaN and the infinities, which JSON lacks, as null.
nlohmann::json JsonNumber(double v);

/// "touchdown", "liftoff", "tof".
std::string EventName(v1::HopEventKind kind);

}  // namespace kurmet::clients
