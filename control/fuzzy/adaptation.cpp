#include "control/fuzzy/adaptation.hpp"

#include <cmath>
#include <stdexcept>

namespace kurmet::control::fuzzy {
namespace {

// v_o, the second input of Table 3.3 (the rule index's second digit).
constexpr int kVelocityInput = 1;

}  // namespace

std::vector<std::string> CheckGains(const AdaptationGains& g) {
  std::vector<std::string> problems;
  if (!(std::isfinite(g.height_gain_rad_m) && g.height_gain_rad_m >= 0)) {
    problems.push_back("height_gain_rad_m must be finite and >= 0");
  }
  if (!(std::isfinite(g.velocity_gain_rad_m_s) && g.velocity_gain_rad_m_s >= 0)) {
    problems.push_back(
        "velocity_gain_rad_m_s must be finite and >= 0 (the minus sign of the "
        "training heuristic is built in)");
  }
  for (auto [name, value] : {std::pair{"height_shared_fraction", g.height_shared_fraction},
                             std::pair{"velocity_shared_fraction", g.velocity_shared_fraction}}) {
    if (!(value >= 0 && value <= 1)) problems.push_back(std::string(name) + " must be in [0, 1]");
  }
  return problems;
}

Adaptation::Adaptation(const MembershipCentres& centres) : centres_(centres) {
  const Rulebase shape(centres);  // validates
  offsets_.resize(static_cast<std::size_t>(shape.size()));
  updates_.resize(offsets_.size());
  velocity_cell_count_ = shape.count(kVelocityInput);
  velocity_cell_of_rule_.resize(offsets_.size());
  for (int flat = 0; flat < shape.size(); ++flat) {
    velocity_cell_of_rule_[static_cast<std::size_t>(flat)] =
        shape.Index(flat).digit[kVelocityInput] - 1;
  }
}

namespace {

std::size_t Checked(int flat, int size) {
  if (flat < 0 || flat >= size) {
    throw std::out_of_range("flat rule position " + std::to_string(flat) + " not in 0.." +
                            std::to_string(size - 1));
  }
  return static_cast<std::size_t>(flat);
}

}  // namespace

FuzzyOutputs Adaptation::offset(int flat) const {
  return offsets_[Checked(flat, size())];
}

int Adaptation::updates(int flat) const {
  return updates_[Checked(flat, size())];
}

int Adaptation::adapted_rules() const {
  int n = 0;
  for (const int u : updates_) n += u > 0;
  return n;
}

bool Adaptation::Update(const std::vector<ActiveRule>& active, double height_error_m,
                        double velocity_error_m_s, const AdaptationGains& gains) {
  if (!std::isfinite(height_error_m) || !std::isfinite(velocity_error_m_s)) return false;
  double sum_of_squares = 0;
  for (const ActiveRule& a : active) {
    (void)Checked(a.flat, size());
    if (!std::isfinite(a.certainty)) return false;
    sum_of_squares += a.certainty * a.certainty;
  }
  const double comm_shared = gains.height_shared_fraction;
  const double diff_shared = gains.velocity_shared_fraction;
  const bool any_shared = comm_shared > 0 || diff_shared > 0;

  // The active rules, by their certainties (Eq. 3.7-3.8).
  const double scale = gains.normalised && sum_of_squares > 0 ? 1.0 / sum_of_squares : 1.0;
  for (const ActiveRule& a : active) {
    FuzzyOutputs& u = offsets_[static_cast<std::size_t>(a.flat)];
    const double weight = scale * a.certainty;
    u.thrust_comm_motor_rad +=
        gains.height_gain_rad_m * (1 - comm_shared) * weight * height_error_m;
    u.thrust_diff_motor_rad -=
        gains.velocity_gain_rad_m_s * (1 - diff_shared) * weight * velocity_error_m_s;
    if (!any_shared) ++updates_[static_cast<std::size_t>(a.flat)];
  }
  if (!any_shared) return true;

  // Every rule of the active v_o cells, by the cell's certainty; the active rules are among
  // them, so each moved rule is counted once here.
  std::vector<double> cell_certainty(static_cast<std::size_t>(velocity_cell_count_), 0.0);
  std::vector<bool> cell_active(cell_certainty.size(), false);
  for (const ActiveRule& a : active) {
    const auto cell =
        static_cast<std::size_t>(velocity_cell_of_rule_[static_cast<std::size_t>(a.flat)]);
    cell_certainty[cell] += a.certainty;
    cell_active[cell] = true;
  }
  double cell_squares = 0;
  for (const double c : cell_certainty) cell_squares += c * c;
  const double cell_scale = gains.normalised && cell_squares > 0 ? 1.0 / cell_squares : 1.0;
  for (std::size_t flat = 0; flat < offsets_.size(); ++flat) {
    const auto cell = static_cast<std::size_t>(velocity_cell_of_rule_[flat]);
    if (!cell_active[cell]) continue;
    const double weight = cell_scale * cell_certainty[cell];
    offsets_[flat].thrust_comm_motor_rad +=
        gains.height_gain_rad_m * comm_shared * weight * height_error_m;
    offsets_[flat].thrust_diff_motor_rad -=
        gains.velocity_gain_rad_m_s * diff_shared * weight * velocity_error_m_s;
    ++updates_[flat];
  }
  return true;
}

Rulebase Adaptation::Apply(const Rulebase& trained) const {
  if (!(trained.centres() == centres_)) {
    throw std::invalid_argument(
        "the adaptation's membership centres differ from the rulebase's: it adapts another "
        "rulebase");
  }
  Rulebase adapted = trained;
  for (int flat = 0; flat < size(); ++flat) {
    FuzzyOutputs& u = adapted.mutable_rule(flat).outputs;
    u.thrust_comm_motor_rad += offsets_[static_cast<std::size_t>(flat)].thrust_comm_motor_rad;
    u.thrust_diff_motor_rad += offsets_[static_cast<std::size_t>(flat)].thrust_diff_motor_rad;
  }
  return adapted;
}

void Adaptation::Set(int flat, FuzzyOutputs offset, int updates) {
  const std::size_t k = Checked(flat, size());
  offsets_[k] = offset;
  updates_[k] = updates;
}

}  // namespace kurmet::control::fuzzy
