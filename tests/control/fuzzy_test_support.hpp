// Shared by the fuzzy-controller tests: temporary directories, rulebases with seeded
// random contents, and exact comparison of rulebases.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "control/fuzzy/rulebase.hpp"
#include "tests/temporary_directory.hpp"

namespace kurmet::control::fuzzy::testing {

/// True if the text (an error message, a file) contains the part.
inline bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

using kurmet::testing::MakeTemporaryDirectory;

/// Outputs uniform in [40, 80] and [-10, 10] rad with the digits of full doubles; a third of
/// the rules with a training record (some errors not measured), optional metadata.
inline Rulebase RandomRulebase(std::uint64_t seed, MembershipCentres centres = {},
                               bool with_metadata = true) {
  std::mt19937_64 rng(seed);
  Rulebase rb(std::move(centres));
  std::uniform_real_distribution<double> comm(40, 80), diff(-10, 10), error(-0.01, 0.01);
  for (int flat = 0; flat < rb.size(); ++flat) {
    Rule& r = rb.mutable_rule(flat);
    r.outputs = {comm(rng), diff(rng)};
    if (flat % 3 == 0) {
      RuleTraining t;
      t.iterations = static_cast<int>(rng() % 300);
      t.converged = flat % 2 == 0;
      t.height_error_m = flat % 9 == 0 ? NAN : error(rng);
      t.velocity_error_m_s = error(rng);
      r.training = t;
    }
  }
  if (with_metadata) {
    rb.set_metadata_json(R"({"trained_by":"test","seed":)" + std::to_string(seed) +
                         R"(,"plant":{"config":"kurmet.yaml","overrides":[]}})");
  }
  return rb;
}

inline bool SameDouble(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

/// Bit for bit, NaN equal to NaN.
inline void ExpectSameRulebase(const Rulebase& a, const Rulebase& b) {
  ASSERT_EQ(a.centres(), b.centres());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.metadata_json(), b.metadata_json());
  for (int flat = 0; flat < a.size(); ++flat) {
    SCOPED_TRACE("rule " + ToString(a.Index(flat)));
    const Rule &x = a.rule(flat), &y = b.rule(flat);
    EXPECT_TRUE(SameDouble(x.outputs.thrust_comm_motor_rad, y.outputs.thrust_comm_motor_rad));
    EXPECT_TRUE(SameDouble(x.outputs.thrust_diff_motor_rad, y.outputs.thrust_diff_motor_rad));
    ASSERT_EQ(x.training.has_value(), y.training.has_value());
    if (x.training) {
      EXPECT_EQ(x.training->iterations, y.training->iterations);
      EXPECT_EQ(x.training->converged, y.training->converged);
      EXPECT_TRUE(SameDouble(x.training->height_error_m, y.training->height_error_m));
      EXPECT_TRUE(SameDouble(x.training->velocity_error_m_s, y.training->velocity_error_m_s));
    }
  }
}

/// The message of the std::runtime_error f throws ("" and a test failure if none).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error";
  return "";
}

}  // namespace kurmet::control::fuzzy::testing
