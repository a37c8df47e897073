// Training the fuzzy rulebase in simulation (Sec. 3.5, Table 3.4). Each rule is trained by
// single-cycle test hops from a TOF at its premise's h_o and v_o, updating the estimated
// outputs from the errors of the next TOF (comm += w_h e_h, diff -= w_v e_v) until both
// errors are inside delta_h and delta_v. Training starts at the centre rule (2422) from the
// configured seed; every other rule is seeded from an adjacent trained rule, its parent in a
// fixed breadth-first plan (Fig. 3.11). A rule depends only on its parent, so rules whose
// parents are trained run in parallel on all threads, and the result is the same for any
// thread count. With training.hopping_start_pass a second pass trains every rule again from
// its first result, its test hops starting after a warm-up hop (test_hop.hpp).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "control/fuzzy/rulebase.hpp"
#include "control/hopping/hopping_parameters.hpp"
#include "control/hopping/hopping_state_machine.hpp"
#include "plant/integrator.hpp"
#include "plant/plant_model.hpp"

namespace kurmet::control {

/// The training plan: rules in breadth-first order from the centre rule, each with the rule
/// it is seeded from (-1 for the centre rule).
struct TrainingPlan {
  std::vector<int> order;   // flat rule indices
  std::vector<int> parent;  // by flat index
};
TrainingPlan MakeTrainingPlan(const fuzzy::Rulebase& rulebase);

struct TrainingProgress {
  int pass = 1;  // 2: the hopping-start pass
  int passes = 1;
  int rules_done = 0;  // in this pass
  int rules_total = 0;
  int test_hops = 0;
  double elapsed_s = 0;
  double eta_s = 0;  // of every pass left, at this pass' mean time per rule so far
};

/// How the height and velocity of the next TOF answer the outputs (comm, diff), row-major
/// [dh/dcomm, dh/ddiff, dv/dcomm, dv/ddiff]: learnt by the accelerated update.
using OutputSensitivity = std::array<double, 4>;

/// What training one rule in one pass gave: everything a rule passes on to those seeded
/// from it, so that a training resumed from a record of these ends as the one not stopped.
struct TrainedRule {
  fuzzy::FuzzyOutputs outputs;
  fuzzy::RuleTraining training;
  OutputSensitivity sensitivity{};
};

struct TrainingOptions {
  int threads = 0;  // 0: every hardware thread
  /// After every rule trained (from the training's threads, one call at a time).
  std::function<void(const TrainingProgress&)> on_progress;
  /// A record of rules trained before (a resumed job): a rule found here is taken as it is,
  /// not trained again. Called from the training's threads, one call at a time.
  std::function<std::optional<TrainedRule>(int pass, int rule)> recorded;
  /// After every rule trained (not those taken from the record), one call at a time, before
  /// any rule seeded from it starts: where a job records it. An exception from it (or from
  /// recorded) stops the training after the rules under way and comes out of TrainRulebase.
  std::function<void(int pass, int rule, const TrainedRule&)> on_trained;
  /// Asked before each rule starts: true stops the training after the rules under way.
  std::function<bool()> cancelled;

  static TrainingOptions OnThreads(int threads) {
    TrainingOptions o;
    o.threads = threads;
    return o;
  }
};

struct TrainingSummary {
  bool cancelled = false;  // TrainingOptions::cancelled stopped it; the rulebase is partial
  int rules = 0;
  int converged = 0;
  int test_hops = 0;
  double elapsed_s = 0;
  std::vector<int> unconverged;  // flat indices, in flat order
};

/// The sensitivity Table 3.4's weights stand for: its update is a Newton step on it.
OutputSensitivity ThesisSensitivity(const TrainingParameters& training);

/// Trains one rule from seed; returns its training record and sets *outputs to the trained
/// outputs, or, if it did not converge, to those of its best test hop (the record's errors
/// are that hop's). *sensitivity (accelerated update) is the starting estimate and receives
/// the learnt one. With a warm-up thrust every test hop starts after a warm-up hop
/// (test_hop.hpp), and the targets are relative to the TOF it ends in.
fuzzy::RuleTraining TrainRule(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const HoppingParameters& parameters,
                              const fuzzy::FuzzyInputs& premise, const fuzzy::FuzzyOutputs& seed,
                              fuzzy::FuzzyOutputs* outputs, OutputSensitivity* sensitivity,
                              const std::optional<HopThrust>& warm_up = {});

/// Trains every rule of a rulebase over the configured centres. The training plan's
/// traversal, not the order rules finish in, decides every seed, so the result is the same
/// for any thread count and for any mix of recorded and trained rules.
fuzzy::Rulebase TrainRulebase(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const HoppingParameters& parameters, const TrainingOptions& options,
                              TrainingSummary* summary);

}  // namespace kurmet::control
