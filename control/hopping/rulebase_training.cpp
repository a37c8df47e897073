#include "control/hopping/rulebase_training.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "control/hopping/test_hop.hpp"

namespace kurmet::control {

TrainingPlan MakeTrainingPlan(const fuzzy::Rulebase& rulebase) {
  TrainingPlan plan;
  plan.parent.assign(static_cast<std::size_t>(rulebase.size()), -2);  // -2: not reached yet
  const int first = rulebase.Flat(rulebase.CentreRule());
  plan.parent[first] = -1;
  plan.order.push_back(first);
  for (std::size_t next = 0; next < plan.order.size(); ++next) {
    const int rule = plan.order[next];
    for (const fuzzy::RuleIndex& n : rulebase.Neighbours(rulebase.Index(rule))) {
      const int flat = rulebase.Flat(n);
      if (plan.parent[flat] != -2) continue;
      plan.parent[flat] = rule;
      plan.order.push_back(flat);
    }
  }
  return plan;
}

fuzzy::RuleTraining TrainRule(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const HoppingParameters& parameters,
                              const fuzzy::FuzzyInputs& premise, const fuzzy::FuzzyOutputs& seed,
                              fuzzy::FuzzyOutputs* outputs) {
  const TrainingParameters& t = parameters.training;
  const double desired_height_m = premise.height_m + premise.delta_height_m;
  const double desired_velocity_m_s = premise.velocity_m_s + premise.delta_velocity_m_s;
  fuzzy::FuzzyOutputs estimate = seed;
  fuzzy::RuleTraining record;
  while (record.iterations < t.max_iterations) {
    const fuzzy::ThrustAngles thrust = fuzzy::ToThrustAngles(estimate);
    const TestHopResult hop =
        RunTestHop(model, integrator, parameters, {premise.height_m, premise.velocity_m_s},
                   {thrust.thigh_motor_rad, thrust.shank_motor_rad});
    ++record.iterations;
    if (!hop.outcome) break;  // a failed hop ends the rule's training, unconverged
    record.height_error_m = desired_height_m - hop.outcome->height_m;
    record.velocity_error_m_s = desired_velocity_m_s - hop.outcome->velocity_m_s;
    if (std::abs(record.height_error_m) < t.height_tolerance_m &&
        std::abs(record.velocity_error_m_s) < t.velocity_tolerance_m_s) {
      record.converged = true;
      break;
    }
    estimate.thrust_comm_motor_rad += t.height_weight_rad_m * record.height_error_m;
    estimate.thrust_diff_motor_rad -= t.velocity_weight_rad_m_s * record.velocity_error_m_s;
  }
  *outputs = estimate;
  return record;
}

fuzzy::Rulebase TrainRulebase(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const HoppingParameters& parameters, const TrainingOptions& options,
                              TrainingSummary* summary) {
  fuzzy::MembershipCentres centres;
  centres.centres = parameters.centres;
  fuzzy::Rulebase rulebase(centres);
  const TrainingPlan plan = MakeTrainingPlan(rulebase);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(rulebase.size()));
  for (int rule : plan.order) {
    if (plan.parent[rule] >= 0) children[plan.parent[rule]].push_back(rule);
  }

  const auto start = std::chrono::steady_clock::now();
  std::mutex mutex;
  std::condition_variable ready_changed;
  std::deque<int> ready = {plan.order.front()};
  int done = 0;
  int test_hops = 0;
  const int total = static_cast<int>(plan.order.size());

  auto worker = [&] {
    std::unique_lock lock(mutex);
    while (true) {
      ready_changed.wait(lock, [&] { return !ready.empty() || done == total; });
      if (ready.empty()) return;
      const int rule = ready.front();
      ready.pop_front();
      const int parent = plan.parent[rule];
      const fuzzy::FuzzyOutputs seed =
          parent < 0 ? fuzzy::FuzzyOutputs{parameters.training.first_rule_comm_motor_rad,
                                           parameters.training.first_rule_diff_motor_rad}
                     : rulebase.rule(parent).outputs;
      const fuzzy::FuzzyInputs premise = rulebase.RuleCentre(rulebase.Index(rule));
      lock.unlock();
      fuzzy::FuzzyOutputs outputs;
      const fuzzy::RuleTraining record =
          TrainRule(model, integrator, parameters, premise, seed, &outputs);
      lock.lock();
      fuzzy::Rule& r = rulebase.mutable_rule(rule);
      r.outputs = outputs;
      r.training = record;
      ++done;
      test_hops += record.iterations;
      for (int child : children[rule]) ready.push_back(child);
      if (options.on_progress) {
        TrainingProgress progress;
        progress.rules_done = done;
        progress.rules_total = total;
        progress.test_hops = test_hops;
        progress.elapsed_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.eta_s = progress.elapsed_s / done * (total - done);
        options.on_progress(progress);
      }
      ready_changed.notify_all();
    }
  };
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  if (threads < 1) threads = 1;
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();

  if (summary) {
    *summary = TrainingSummary{};
    summary->rules = total;
    summary->test_hops = test_hops;
    summary->elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (int flat = 0; flat < rulebase.size(); ++flat) {
      const auto& tr = rulebase.rule(flat).training;
      if (tr && tr->converged) {
        ++summary->converged;
      } else {
        summary->unconverged.push_back(flat);
      }
    }
  }
  return rulebase;
}

}  // namespace kurmet::control
