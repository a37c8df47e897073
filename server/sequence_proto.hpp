// Sequence kinds <-> kurmet.v1 messages, by field name and for every kind alike: a kind's
// spec and result messages have the fields of its C++ spec and result (control/
// sequence_kind.hpp), and the SequenceSpec / SequenceResult field of a kind has the kind's
// name, so no kind needs conversion code of its own.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/hop_events.hpp"
#include "control/runner.hpp"
#include "control/sequence_kind.hpp"
#include "kurmet/v1/robot_service.pb.h"
#include "server/status_details.hpp"

namespace kurmet::server {

struct ParsedSpec {
  const control::SequenceKind* kind = nullptr;
  std::unique_ptr<control::SequenceSpec> spec;  // the defaults, overridden by the set fields
};

/// The kind the request names and its spec. INVALID_ARGUMENT naming the field ("spec")
/// when no kind is set.
std::optional<ServiceError> SpecFromProto(const v1::SequenceSpec& proto, ParsedSpec* parsed);

/// Every field of the spec (defaults resolved) into the kind's field of *proto.
void SpecToProto(const control::SequenceKind& kind, control::SequenceSpec& spec,
                 v1::SequenceSpec* proto);

/// The result of a completed run: the events the host detected, the robot time run, the
/// integrator (simulated robots) and the controller's result fields in the kind's field.
v1::SequenceResult ResultToProto(const control::SequenceKind& kind, const control::RunResult& run,
                                 const control::SequenceController& controller,
                                 const std::string& integrator);

/// A step record of a kind (SequenceController::TakeSteps) as the update of the kind's step
/// field (SequenceUpdate.hop).
v1::SequenceUpdate StepToProto(const control::SequenceKind& kind,
                               const std::vector<control::ResultField>& step);

/// The spec's problems (SequenceSpec::Check style) as INVALID_ARGUMENT / FIELD_OUT_OF_RANGE,
/// each field named by its path in RunSequenceRequest ("spec.drop.torso_height_m").
std::optional<ServiceError> SpecProblems(const control::SequenceKind& kind,
                                         const std::vector<std::string>& problems);

v1::HopEvent ToProto(const control::HopEvent& event);
control::HopEvent FromProto(const v1::HopEvent& event);

/// Problems with how the kinds and the proto match (a field missing on either side, a type
/// that differs); empty when they agree. The service refuses to start otherwise.
std::vector<std::string> CheckKindsAgainstProto();

}  // namespace kurmet::server
