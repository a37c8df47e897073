// The kinds of motion sequence kurmet runs (the drop, the scripted hop; the hop, the jump
// later), registered once in sequence_kinds.cpp. A kind is a specification (its settings,
// each field listed once with its name, command-line option and help), a controller made
// from it, and a result. The service (one RunSequence call, server/sequence_proto.hpp) and
// both command-line programs (one subcommand per kind, clients/) are built from this list:
// a new kind is a controller, a spec and result here, their proto messages of the same
// field names, and one line in SequenceKinds().
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/controller.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {

struct SpecField;

/// A repeated message field of a specification (the hop profile's segments): a list the
/// conversions size and then fill element by element through each element's fields.
struct SpecList {
  std::function<std::size_t()> size;
  std::function<void(std::size_t)> resize;
  std::function<std::vector<SpecField>(std::size_t)> element;  // the fields of element i
};

/// A string field that takes one of a few words (the jump's launch: drop, ground, hopping),
/// given as the option's value; Check refuses any other (CheckChoice).
struct SpecChoice {
  std::string* value;
  std::vector<std::string> allowed;
};

/// One field of a specification: its name (as in the proto message, unit in the name), where
/// it lives, and its command-line option (without the dashes; nullptr: not an option). A
/// string field's option names a file whose contents become the value (--rulebase FILE); a
/// choice's option is one of its words. Scalars, strings and choices have presence in the
/// proto (unset: the default); a list unset is empty.
struct SpecField {
  const char* name;
  std::variant<double*, bool*, int*, std::string*, SpecList, SpecChoice> value;
  const char* option = nullptr;
  const char* help = "";
};

/// The SpecList of a std::vector<T>, each element's fields given by fields(element).
template <class T>
SpecList ListOf(std::vector<T>& list, std::vector<SpecField> (*fields)(T&)) {
  return {[&list] { return list.size(); }, [&list](std::size_t n) { list.resize(n); },
          [&list, fields](std::size_t i) { return fields(list.at(i)); }};
}

struct ResultField;
/// A message field of a result: rows of fields, one per message of a repeated field (the
/// hop records), exactly one for a singular message field (the hop summary).
struct ResultRecords {
  std::vector<std::vector<ResultField>> rows;
};

/// One field of a result: name (as in the proto message) and value.
struct ResultField {
  const char* name;
  std::variant<double, int, bool, std::string, ResultRecords> value;
};

/// A controller of a sequence kind: runs, then reports its result fields.
class SequenceController : public Controller {
 public:
  virtual std::vector<ResultField> Result() const = 0;
  /// The records of the steps completed since the last call (one per hop for the hop kind),
  /// each the fields of the kind's step message: the server polls it after every tick and
  /// streams each record as it comes. Kinds without steps return none.
  virtual std::vector<std::vector<ResultField>> TakeSteps() { return {}; }
  /// The fields of one step record (values arbitrary), for checking them against the proto;
  /// empty for kinds without steps.
  virtual std::vector<ResultField> StepFields() const { return {}; }
};

/// Where a spec runs: the host's model of the robot and the configs directory (the hopping
/// configuration, the shipped rulebase).
struct SequenceEnvironment {
  const plant::PlantModel* model = nullptr;
  std::filesystem::path config_dir;  // plant::FindConfigDir's flag: empty = the usual lookup
};

/// A kind's settings, with its defaults until changed through Fields().
class SequenceSpec {
 public:
  virtual ~SequenceSpec() = default;
  /// Every field, pointing into this object.
  virtual std::vector<SpecField> Fields() = 0;
  /// Loads what the spec needs from where it runs (files of the configs directory, the
  /// parsed JSON of string fields), before Check; problems in Check's wording. Most kinds
  /// need nothing.
  virtual std::vector<std::string> Prepare(const SequenceEnvironment& /*environment*/) {
    return {};
  }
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
  const char* step = nullptr;  // "hop": its SequenceUpdate field of step records; nullptr: none
};

/// Every kind, in the order the programs list them.
const std::vector<SequenceKind>& SequenceKinds();
/// The kind of this name, or nullptr.
const SequenceKind* FindSequenceKind(std::string_view name);

/// "field: value is outside the allowed range [lo, hi] unit": how checks word a problem.
std::string OutOfRange(std::string_view field, double value, double lo, double hi,
                       std::string_view unit);
/// Appends "field: \"value\" is not one of a, b, c" unless value is one of allowed.
void CheckChoice(std::vector<std::string>& problems, std::string_view field,
                 const std::string& value, const std::vector<std::string>& allowed);
/// Appends OutOfRange(...) unless lo <= value <= hi (NaN is always out of range).
void CheckRange(std::vector<std::string>& problems, std::string_view field, double value, double lo,
                double hi, std::string_view unit);

}  // namespace kurmet::control
