// The kinds of motion sequence kurmet runs (the drop, the scripted hop; the hop, the jump
// later), registered once in sequence_kinds.cpp. A kind is a specification (its settings,
// each field listed once with its name, command-line option and help), a controller made
// from it, and a result. The service (one RunSequence call, server/sequence_proto.hpp) and
// both command-line programs (one subcommand per kind, clients/) are built from this list:
// a new kind is a controller, a spec and result here, their proto messages of the same
// field names, and one line in SequenceKinds().
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/controller.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {

/// One field of a specification: its name (as in the proto message, unit in the name), where
/// it lives, and its command-line option (without the dashes; nullptr: not an option).
struct SpecField {
  const char* name;
  std::variant<double*, bool*> value;
  const char* option = nullptr;
  const char* help = "";
};

/// One field of a result: name (as in the proto message) and value.
struct ResultField {
  const char* name;
  double value;
};

/// A controller of a sequence kind: runs, then reports its result fields.
class SequenceController : public Controller {
 public:
  virtual std::vector<ResultField> Result() const = 0;
};

/// A kind's settings, with its defaults until changed through Fields().
class SequenceSpec {
 public:
  virtual ~SequenceSpec() = default;
  /// Every field, pointing into this object.
  virtual std::vector<SpecField> Fields() = 0;
  /// Problems on this robot, each "field: value is outside the allowed range [lo, hi] unit"
  /// (or naming the field first in another way); empty if valid.
  virtual std::vector<std::string> Check(const plant::PlantModel& model) const = 0;
  virtual std::unique_ptr<SequenceController> MakeController() const = 0;
  /// The longest robot time a run may take (s): clients size their deadlines from it.
  virtual double max_robot_time_s() const = 0;
};

struct SequenceKind {
  const char* name;     // "drop": the proto's SequenceSpec / SequenceResult field
  const char* command;  // "drop": the command-line subcommand
  const char* summary;  // one line of help
  std::unique_ptr<SequenceSpec> (*make_spec)();  // a spec with the defaults
};

/// Every kind, in the order the programs list them.
const std::vector<SequenceKind>& SequenceKinds();
/// The kind of this name, or nullptr.
const SequenceKind* FindSequenceKind(std::string_view name);

/// "field: value is outside the allowed range [lo, hi] unit": how checks word a problem.
std::string OutOfRange(std::string_view field, double value, double lo, double hi,
                       std::string_view unit);
/// Appends OutOfRange(...) unless lo <= value <= hi (NaN is always out of range).
void CheckRange(std::vector<std::string>& problems, std::string_view field, double value, double lo,
                double hi, std::string_view unit);

}  // namespace kurmet::control
