// The fuzzy rulebase and its inference (thesis Sec. 3.4): one rule per combination of input
// membership functions, zero-order Sugeno consequences, product inference (Eq. 3.3) and the
// weighted average (Eq. 3.4).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/fuzzy/membership.hpp"

namespace kurmet::control::fuzzy {

/// The controller outputs (Sec. 3.3), motor-side radians like every thrust angle.
struct FuzzyOutputs {
  double thrust_comm_motor_rad = 0;  // theta_thr,comm: mainly the hop height
  double thrust_diff_motor_rad = 0;  // theta_thr,diff: mainly the hop velocity
  bool operator==(const FuzzyOutputs&) const = default;
};

/// The thrust angles the hopping state machine commands, motor side.
struct ThrustAngles {
  double thigh_motor_rad = 0;  // theta_thr,t
  double shank_motor_rad = 0;  // theta_thr,s
};

/// Eq. 3.1-3.2: thigh = comm + diff, shank = comm - diff.
ThrustAngles ToThrustAngles(const FuzzyOutputs& outputs);

/// A rule's index: the 1-based membership-function position of each input, in the order
/// h_o, v_o, dh_d, dv_d. Rule 2422 is h_o = 0.58, v_o = 0, dh_d = 0, dv_d = 0 (Table 3.3).
struct RuleIndex {
  std::array<int, kNumInputs> digit{};
  bool operator==(const RuleIndex&) const = default;
};

/// "2422"
std::string ToString(RuleIndex index);
/// nullopt unless the text is exactly kNumInputs digits, each within 1..(centres of its input).
std::optional<RuleIndex> ParseRuleIndex(std::string_view text, const MembershipCentres& centres);

/// The training report of one rule (Sec. 3.5, Table 3.4): the iterations (test hops) run, and
/// the errors of the last test hop (desired minus actual at the next TOF).
struct RuleTraining {
  int iterations = 0;
  bool converged = false;
  double height_error_m = NAN;
  double velocity_error_m_s = NAN;
};

struct Rule {
  FuzzyOutputs outputs;                  // the consequence
  std::optional<RuleTraining> training;  // none: never trained
};

/// The rules over a fixed grid of membership centres. The shape (centres, rule count) is
/// fixed at construction; the rules' outputs and training records may change.
class Rulebase {
 public:
  /// Every rule with zero outputs and no training record. Throws std::invalid_argument
  /// listing the CheckCentres problems.
  explicit Rulebase(MembershipCentres centres);

  const MembershipCentres& centres() const { return centres_; }
  /// The product of the centre counts: 3 * 7 * 3 * 3 = 189 for Table 3.3.
  int size() const { return static_cast<int>(rules_.size()); }
  /// Membership functions (centres) of an input, and the flat-index step of its digit.
  int count(int input) const { return count_[input]; }
  int stride(int input) const { return stride_[input]; }
  /// Position in the flat order: h_o varies slowest, dv_d fastest (1111, 1112, 1113, 1121, ...).
  /// Throws std::out_of_range if a digit is outside its input's range.
  int Flat(RuleIndex index) const;
  /// The inverse of Flat; throws std::out_of_range outside 0..size()-1.
  RuleIndex Index(int flat) const;
  /// Throw std::out_of_range outside 0..size()-1.
  const Rule& rule(int flat) const;
  Rule& mutable_rule(int flat);
  /// The rules adjacent to index (Sec. 3.5: one digit differs, by 1), in this order: for each
  /// input h_o, v_o, dh_d, dv_d, first the digit minus 1, then plus 1, leaving out those off
  /// the grid. For 2422: 1422, 3422, 2322, 2522, 2412, 2432, 2421, 2423.
  std::vector<RuleIndex> Neighbours(RuleIndex index) const;
  /// The middle of each input, digit (n + 1) / 2: rule 2422 for Table 3.3 (where training
  /// starts, Sec. 3.5).
  RuleIndex CentreRule() const;
  /// The input values at the rule's centre (its premise).
  FuzzyInputs RuleCentre(RuleIndex index) const;

  /// Free-form metadata of the rulebase file (the text of a JSON object), kept as is by
  /// the file formats; empty: none.
  const std::string& metadata_json() const { return metadata_json_; }
  void set_metadata_json(std::string json) { metadata_json_ = std::move(json); }

 private:
  MembershipCentres centres_;
  std::array<int, kNumInputs> count_{};   // centres per input
  std::array<int, kNumInputs> stride_{};  // flat-index step per digit
  std::vector<Rule> rules_;
  std::string metadata_json_;
};

struct ActiveRule {
  int flat = 0;
  double certainty = 0;  // mu_z of Eq. 3.3, > 0
};

struct Inference {
  FuzzyOutputs outputs;
  std::vector<ActiveRule> active;  // at most 2^4 = 16 rules, certainties summing to 1
};

/// Eq. 3.3-3.4 at one input: fuzzifies each input (at most two functions each), takes the
/// product of the certainties of every combination with non-zero certainty and the weighted
/// average of their consequences. Active rules are listed in flat order. Beyond the grid the
/// outer functions saturate, so the outputs are those at the nearest grid boundary. A NaN
/// input gives NaN outputs and no active rule. Allocates only the active list.
Inference Infer(const Rulebase& rulebase, const FuzzyInputs& inputs);

}  // namespace kurmet::control::fuzzy
