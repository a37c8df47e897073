// The controller's inference against an independent implementation: fuzzylite 6.0 (Debian's
// libfuzzylite-dev) evaluating the FLL that ExportFll writes (docs: ecosystem research §1.7).
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "control/fuzzy/fll.hpp"
#include "tests/control/fuzzy_test_support.hpp"

namespace kurmet::control::fuzzy {
namespace {

// Both sides sum at most 16 products of order-100 singletons; they differ in the order of
// the operations only.
constexpr double kFuzzyliteTol = 1e-9;

class FuzzyliteCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    // fuzzylite's defaults would bias the check: activations below 1e-6 are ignored and
    // inputs within 1e-6 of a vertex snap to it; its exporter writes 3 decimals.
    fl::fuzzylite::setMachEps(1e-15);
    fl::fuzzylite::setDecimals(17);
  }

  static std::unique_ptr<fl::Engine> Import(const std::string& fll) {
    std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(fll));
    std::string status;
    EXPECT_TRUE(engine->isReady(&status)) << status;
    std::string name, reason;
    EXPECT_EQ(engine->type(&name, &reason), fl::Engine::TakagiSugeno) << name << ": " << reason;
    return engine;
  }
};

// Inputs spread over the grid and beyond it, half of them snapped to a centre or to the
// midpoint between two centres on some inputs.
std::array<double, kNumInputs> SampleInputs(std::mt19937_64& rng, const MembershipCentres& m) {
  std::array<double, kNumInputs> x{};
  for (int i = 0; i < kNumInputs; ++i) {
    const std::vector<double>& c = m.centres[i];
    const double span = c.back() - c.front();
    const auto pick = std::uniform_int_distribution<std::size_t>(0, c.size() - 1)(rng);
    switch (rng() % 4) {
      case 0:
        x[i] = c[pick];
        break;
      case 1:
        x[i] = pick + 1 < c.size() ? 0.5 * (c[pick] + c[pick + 1]) : c[pick] + 0.1 * span;
        break;
      default:
        x[i] = std::uniform_real_distribution<double>(c.front() - 0.25 * span,
                                                      c.back() + 0.25 * span)(rng);
    }
  }
  return x;
}

void ExpectSameOutputs(const Rulebase& rb, fl::Engine& engine, std::uint64_t seed, int samples) {
  fl::RuleBlock* block = engine.getRuleBlock(0);
  ASSERT_EQ(block->numberOfRules(), static_cast<std::size_t>(rb.size()));
  for (std::size_t k = 0; k < block->numberOfRules(); ++k) {
    ASSERT_TRUE(block->getRule(k)->isLoaded()) << block->getRule(k)->getText();
  }
  std::mt19937_64 rng(seed);
  int inside = 0;
  for (int n = 0; n < samples; ++n) {
    const auto x = SampleInputs(rng, rb.centres());
    bool in_grid = true;
    for (int i = 0; i < kNumInputs; ++i) {
      engine.setInputValue(InputName(i), x[i]);
      in_grid = in_grid && x[i] >= rb.centres().centres[i].front() &&
                x[i] <= rb.centres().centres[i].back();
    }
    inside += in_grid;
    engine.process();
    const FuzzyOutputs ours = Infer(rb, FromArray(x)).outputs;
    const double comm = engine.getOutputValue("thrust_comm_motor_rad");
    const double diff = engine.getOutputValue("thrust_diff_motor_rad");
    ASSERT_NEAR(comm, ours.thrust_comm_motor_rad, kFuzzyliteTol)
        << "at " << x[0] << " " << x[1] << " " << x[2] << " " << x[3];
    ASSERT_NEAR(diff, ours.thrust_diff_motor_rad, kFuzzyliteTol)
        << "at " << x[0] << " " << x[1] << " " << x[2] << " " << x[3];
  }
  EXPECT_GT(inside, samples / 10);
  EXPECT_LT(inside, samples * 9 / 10);
}

TEST_F(FuzzyliteCheck, InferenceMatchesOnTableThreeThree) {
  const Rulebase rb = testing::RandomRulebase(2024);
  const auto engine = Import(ExportFll(rb));
  ExpectSameOutputs(rb, *engine, 1, 20000);
}

TEST_F(FuzzyliteCheck, InferenceMatchesOnAnUnevenGrid) {
  MembershipCentres m;
  m.centres = {{{0.5, 0.6}, {-0.5, -0.1, 0.0, 0.35, 0.5}, {-0.03, 0.0, 0.01}, {-0.2, 0.2}}};
  const Rulebase rb = testing::RandomRulebase(77, m, false);
  const auto engine = Import(ExportFll(rb));
  ExpectSameOutputs(rb, *engine, 2, 10000);
}

// A NaN input fires no rule on either side.
TEST_F(FuzzyliteCheck, NanInput) {
  const Rulebase rb = testing::RandomRulebase(5);
  const auto engine = Import(ExportFll(rb));
  for (int i = 0; i < kNumInputs; ++i) engine->setInputValue(InputName(i), 0.0);
  engine->setInputValue("v_o", fl::nan);
  engine->process();
  EXPECT_TRUE(std::isnan(engine->getOutputValue("thrust_comm_motor_rad")));
  EXPECT_TRUE(std::isnan(Infer(rb, {0.58, NAN, 0, 0}).outputs.thrust_comm_motor_rad));
}

// fuzzylite's own export of the engine reads back through ImportFll: the project's reader
// understands the FLL as fuzzylite writes it (fixed 17 decimals, no kurmet comments).
TEST_F(FuzzyliteCheck, FuzzyliteExportReadsBack) {
  Rulebase rb = testing::RandomRulebase(9, {}, false);
  for (int flat = 0; flat < rb.size(); ++flat) rb.mutable_rule(flat).training.reset();
  const auto engine = Import(ExportFll(rb));
  const std::string theirs = fl::FllExporter().toString(engine.get());
  const Rulebase back = ImportFll(theirs, "fuzzylite export");
  ASSERT_EQ(back.centres(), rb.centres());
  for (int flat = 0; flat < rb.size(); ++flat) {
    // 17 decimals of outputs within [-80, 80] read back to the nearest double or next to it.
    EXPECT_NEAR(back.rule(flat).outputs.thrust_comm_motor_rad,
                rb.rule(flat).outputs.thrust_comm_motor_rad, 1e-14);
    EXPECT_NEAR(back.rule(flat).outputs.thrust_diff_motor_rad,
                rb.rule(flat).outputs.thrust_diff_motor_rad, 1e-14);
  }
}

TEST_F(FuzzyliteCheck, OwnImportOfExportIsExact) {
  const Rulebase rb = testing::RandomRulebase(10);
  testing::ExpectSameRulebase(rb, ImportFll(ExportFll(rb), "rb.fll"));
}

TEST_F(FuzzyliteCheck, MalformedLineIsNamed) {
  std::string fll = ExportFll(testing::RandomRulebase(3));
  // The first term line of h_o loses its class.
  const std::size_t at = fll.find("  term: mf1 Ramp 0.58 0.54\n");
  ASSERT_NE(at, std::string::npos);
  fll.replace(at, 26, "  term: mf1\n");
  const int line = 1 + static_cast<int>(std::count(fll.begin(), fll.begin() + at, '\n'));
  const std::string e = testing::ErrorOf([&] { (void)ImportFll(fll, "bad.fll"); });
  EXPECT_EQ(e, "bad.fll: line " + std::to_string(line) +
                   ": term: expected \"NAME CLASS PARAMETERS...\", found \"mf1\"");
}

}  // namespace
}  // namespace kurmet::control::fuzzy
