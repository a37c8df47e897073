#include "control/fuzzy/adaptation.hpp"

#include <cmath>
#include <stdexcept>

namespace kurmet::control::fuzzy {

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
  return problems;
}

Adaptation::Adaptation(const MembershipCentres& centres) : centres_(centres) {
  const Rulebase shape(centres);  // validates
  offsets_.resize(static_cast<std::size_t>(shape.size()));
  updates_.resize(offsets_.size());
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
  const double scale = gains.normalised && sum_of_squares > 0 ? 1.0 / sum_of_squares : 1.0;
  for (const ActiveRule& a : active) {
    FuzzyOutputs& u = offsets_[static_cast<std::size_t>(a.flat)];
    const double weight = scale * a.certainty;
    u.thrust_comm_motor_rad += gains.height_gain_rad_m * weight * height_error_m;  // Eq. 3.7
    u.thrust_diff_motor_rad -= gains.velocity_gain_rad_m_s * weight * velocity_error_m_s;  // 3.8
    ++updates_[static_cast<std::size_t>(a.flat)];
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
