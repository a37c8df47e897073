#include "control/fuzzy/rulebase.hpp"

#include <limits>
#include <stdexcept>

namespace kurmet::control::fuzzy {

ThrustAngles ToThrustAngles(const FuzzyOutputs& o) {
  return {o.thrust_comm_motor_rad + o.thrust_diff_motor_rad,
          o.thrust_comm_motor_rad - o.thrust_diff_motor_rad};
}

std::string ToString(RuleIndex index) {
  std::string text;
  for (const int d : index.digit) text += static_cast<char>('0' + d);
  return text;
}

std::optional<RuleIndex> ParseRuleIndex(std::string_view text, const MembershipCentres& m) {
  if (text.size() != static_cast<std::size_t>(kNumInputs)) return std::nullopt;
  RuleIndex index;
  for (int i = 0; i < kNumInputs; ++i) {
    const char c = text[i];
    if (c < '1' || c > '9') return std::nullopt;
    index.digit[i] = c - '0';
    if (index.digit[i] > static_cast<int>(m.centres[i].size())) return std::nullopt;
  }
  return index;
}

namespace {

std::string JoinProblems(const std::vector<std::string>& problems) {
  std::string text;
  for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
  return text;
}

}  // namespace

Rulebase::Rulebase(MembershipCentres centres) : centres_(std::move(centres)) {
  if (const auto problems = CheckCentres(centres_); !problems.empty()) {
    throw std::invalid_argument("invalid membership centres: " + JoinProblems(problems));
  }
  int size = 1;
  for (int i = kNumInputs - 1; i >= 0; --i) {
    count_[i] = static_cast<int>(centres_.centres[i].size());
    stride_[i] = size;
    size *= count_[i];
  }
  rules_.resize(static_cast<std::size_t>(size));
}

int Rulebase::Flat(RuleIndex index) const {
  int flat = 0;
  for (int i = 0; i < kNumInputs; ++i) {
    if (index.digit[i] < 1 || index.digit[i] > count_[i]) {
      throw std::out_of_range("rule index digit " + std::to_string(i + 1) + " (" + InputName(i) +
                              ") is " + std::to_string(index.digit[i]) + ", not in 1.." +
                              std::to_string(count_[i]));
    }
    flat += (index.digit[i] - 1) * stride_[i];
  }
  return flat;
}

RuleIndex Rulebase::Index(int flat) const {
  if (flat < 0 || flat >= size()) {
    throw std::out_of_range("flat rule position " + std::to_string(flat) + " not in 0.." +
                            std::to_string(size() - 1));
  }
  RuleIndex index;
  for (int i = 0; i < kNumInputs; ++i) {
    index.digit[i] = flat / stride_[i] + 1;
    flat %= stride_[i];
  }
  return index;
}

const Rule& Rulebase::rule(int flat) const {
  if (flat < 0 || flat >= size()) (void)Index(flat);  // throws, naming the range
  return rules_[static_cast<std::size_t>(flat)];
}

Rule& Rulebase::mutable_rule(int flat) {
  if (flat < 0 || flat >= size()) (void)Index(flat);
  return rules_[static_cast<std::size_t>(flat)];
}

std::vector<RuleIndex> Rulebase::Neighbours(RuleIndex index) const {
  (void)Flat(index);
  std::vector<RuleIndex> neighbours;
  for (int i = 0; i < kNumInputs; ++i) {
    for (const int step : {-1, +1}) {
      RuleIndex n = index;
      n.digit[i] += step;
      if (n.digit[i] >= 1 && n.digit[i] <= count_[i]) neighbours.push_back(n);
    }
  }
  return neighbours;
}

RuleIndex Rulebase::CentreRule() const {
  RuleIndex index;
  for (int i = 0; i < kNumInputs; ++i) index.digit[i] = (count_[i] + 1) / 2;
  return index;
}

FuzzyInputs Rulebase::RuleCentre(RuleIndex index) const {
  (void)Flat(index);
  std::array<double, kNumInputs> x{};
  for (int i = 0; i < kNumInputs; ++i) x[i] = centres_.centres[i][index.digit[i] - 1];
  return FromArray(x);
}

Inference Infer(const Rulebase& rulebase, const FuzzyInputs& inputs) {
  constexpr int kCombinations = 1 << kNumInputs;
  const std::array<double, kNumInputs> x = AsArray(inputs);
  std::array<Membership, kNumInputs> m;
  Inference result;
  for (int i = 0; i < kNumInputs; ++i) {
    m[i] = Fuzzify(rulebase.centres().centres[i], x[i]);
    if (std::isnan(m[i].lower_certainty)) {
      result.outputs = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::quiet_NaN()};
      return result;
    }
  }
  result.active.reserve(kCombinations);
  // Each bit of the combination picks the lower (0) or upper (1) function of one input,
  // h_o in the highest bit, so the combinations come in flat order.
  double sum_certainty = 0, sum_comm = 0, sum_diff = 0;
  for (int combination = 0; combination < kCombinations; ++combination) {
    double certainty = 1.0;  // Eq. 3.3
    int flat = 0;
    for (int i = 0; i < kNumInputs && certainty > 0.0; ++i) {
      const int upper = (combination >> (kNumInputs - 1 - i)) & 1;
      certainty *= upper ? 1.0 - m[i].lower_certainty : m[i].lower_certainty;
      flat += (m[i].lower + upper) * rulebase.stride(i);
    }
    if (!(certainty > 0.0)) continue;
    const FuzzyOutputs& u = rulebase.rule(flat).outputs;
    sum_certainty += certainty;
    sum_comm += certainty * u.thrust_comm_motor_rad;
    sum_diff += certainty * u.thrust_diff_motor_rad;
    result.active.push_back({flat, certainty});
  }
  // Eq. 3.4; the certainties sum to 1 up to rounding, which the division removes.
  result.outputs = {sum_comm / sum_certainty, sum_diff / sum_certainty};
  for (ActiveRule& a : result.active) a.certainty /= sum_certainty;
  return result;
}

}  // namespace kurmet::control::fuzzy
