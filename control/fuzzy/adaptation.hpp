// On-line adaptation of the rule singletons (thesis Sec. 3.6, Eq. 3.5-3.8), kept apart from
// the trained rulebase: per-rule offsets that Apply adds to it, and their own file, backed
// up before each run so that a bad adaptation never destroys the previous one.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "control/fuzzy/membership.hpp"
#include "control/fuzzy/rulebase.hpp"

namespace kurmet::control::fuzzy {

/// The adaptation gains, both >= 0 in the sense of the training heuristics of Table 3.4
/// ("the adaptation heuristics are the same as the ones used in the simulated training"):
///   u_comm += K1 * mu_z * e_h   (Eq. 3.7: more thrust when the hop fell short)
///   u_diff -= K2 * mu_z * e_v   (Eq. 3.8 with K2 printed there = -velocity_gain: Table 3.4
///                                decreases theta_thr,diff for a positive velocity error)
/// with e_h = h_d - h and e_v = v_d - v (Eq. 3.5-3.6). Training uses the same form with
/// w_h = 30 rad/m and w_v = 0.8 rad/(m/s) at certainty 1.
/// normalised divides both updates by the sum of the active rules' squared certainties, so
/// that the inferred output itself moves by K1 e_h and -K2 e_v wherever the hop was (the
/// normalised least-mean-squares step): Eq. 3.7-3.8 as printed move it by K x e x sum(mu^2),
/// which is 1 at a rule's centre and 1/16 halfway between centres in all four inputs.
///
/// The shared fractions split each correction in two. The shared part moves every rule of
/// the hop's v_o cells alike, whatever its h_o, dh_d and dv_d, by the cell's certainty (the
/// sum of its active rules' certainties); the rest moves the active rules as above. A plant
/// that differs from the trained one needs about the same extra thrust at every height and
/// desired change in the rulebase's range, and the shared part learns that offset while the
/// way the thrust varies with h_o, dh_d and dv_d stays as the training left it; moved rule by
/// rule, a hop sequence that climbs or alternates teaches the rules of each side a different
/// offset, and the slope between them can drive the hops into a period-2 oscillation
/// (docs/CONTROL.md §4). 0 is Eq. 3.7-3.8 alone. With normalised, each part is normalised on
/// its own, so the output still moves by K1 e_h and -K2 e_v at the hop.
struct AdaptationGains {
  double height_gain_rad_m = 0;      // K1
  double velocity_gain_rad_m_s = 0;  // -K2 of Eq. 3.8, in rad per (m/s)
  bool normalised = false;
  double height_shared_fraction = 0;    // of the comm update, in [0, 1]
  double velocity_shared_fraction = 0;  // of the diff update, in [0, 1]
};

/// Every problem: each gain finite and >= 0, each shared fraction in [0, 1].
std::vector<std::string> CheckGains(const AdaptationGains& gains);

class Adaptation {
 public:
  /// No offsets, no updates; throws std::invalid_argument if the centres are invalid.
  explicit Adaptation(const MembershipCentres& centres);

  const MembershipCentres& centres() const { return centres_; }
  int size() const { return static_cast<int>(offsets_.size()); }
  /// The sum of the updates of a rule so far; throws std::out_of_range off the grid.
  FuzzyOutputs offset(int flat) const;
  /// How many updates changed a rule.
  int updates(int flat) const;
  /// Rules with at least one update.
  int adapted_rules() const;

  /// Eq. 3.7-3.8 for the rules active at the previous TOF (Infer's active list there) and the
  /// errors of the hop since (desired at the previous TOF minus actual now), with the gains'
  /// shared parts spread over those rules' v_o cells (gains as CheckGains accepts them).
  /// Returns false and
  /// changes nothing if an error or a certainty is not finite (a lost measurement must not
  /// poison the offsets). Throws std::out_of_range for a rule off the grid.
  bool Update(const std::vector<ActiveRule>& active, double height_error_m,
              double velocity_error_m_s, const AdaptationGains& gains);

  /// trained with the offsets added (training records and metadata as in trained); throws
  /// std::invalid_argument if its centres differ.
  Rulebase Apply(const Rulebase& trained) const;

  /// Sets a rule's record (the file reader); throws std::out_of_range off the grid.
  void Set(int flat, FuzzyOutputs offset, int updates);

 private:
  MembershipCentres centres_;
  std::vector<FuzzyOutputs> offsets_;
  std::vector<int> updates_;
  std::vector<int> velocity_cell_of_rule_;  // per flat rule: its v_o position, 0-based
  int velocity_cell_count_ = 0;
};

// The adaptation file, versioned JSON:
//   {"format": "kurmet.adaptation", "version": 1, "centres": {...},
//    "rules": [{"index": "2422", "thrust_comm_offset_motor_rad": 0.3,
//               "thrust_diff_offset_motor_rad": -0.05, "updates": 12}, ...]}
// listing only the rules with updates > 0, each at most once.
inline constexpr const char* kAdaptationFormat = "kurmet.adaptation";

/// Throws std::runtime_error naming source_name and each problem (rule index or JSON pointer).
Adaptation ParseAdaptationJson(std::string_view text, const std::string& source_name);
/// Exact (every double reads back bit for bit); throws std::invalid_argument for a
/// non-finite offset.
std::string AdaptationToJson(const Adaptation& adaptation);

/// A missing file is an empty adaptation over centres (the caller decides whether that is
/// allowed). Anything else that is wrong (unreadable, not JSON, invalid, centres other than
/// the given ones) throws std::runtime_error naming the file and the problem: never a
/// silent reset.
Adaptation ReadAdaptationFile(const std::filesystem::path& path, const MembershipCentres& centres);

/// The path of the backup WriteAdaptationFile makes: path + ".bak".
std::filesystem::path AdaptationBackupPath(const std::filesystem::path& path);

/// First copies an existing file to its backup (path + ".bak", replacing the previous
/// backup), then writes atomically (temporary file, fsync, rename). Throws
/// std::runtime_error naming the file; the file at path is then unchanged.
void WriteAdaptationFile(const std::filesystem::path& path, const Adaptation& adaptation);

}  // namespace kurmet::control::fuzzy
