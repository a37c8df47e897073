#include "control/hopping/rulebase_training.hpp"

#include <algorithm>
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

OutputSensitivity ThesisSensitivity(const TrainingParameters& t) {
  // comm += w_h e_h and diff -= w_v e_v are Newton steps for dh/dcomm = 1 / w_h and
  // dv/ddiff = -1 / w_v, without cross terms.
  return {1.0 / t.height_weight_rad_m, 0.0, 0.0, -1.0 / t.velocity_weight_rad_m_s};
}

namespace {

/// The accelerated step: the Newton step on the sensitivity, each output's change clipped.
/// False if the sensitivity is singular or has lost the signs of Sec. 4.2's heuristics
/// (more comm, higher; more diff, slower).
bool NewtonStep(const OutputSensitivity& j, double height_error_m, double velocity_error_m_s,
                double max_step, double* d_comm, double* d_diff) {
  const double det = j[0] * j[3] - j[1] * j[2];
  if (!(j[0] > 0 && j[3] < 0 && std::abs(det) > 1e-12)) return false;
  // Solve J dx = e (e: desired minus actual, so the step closes the error).
  *d_comm =
      std::clamp((j[3] * height_error_m - j[1] * velocity_error_m_s) / det, -max_step, max_step);
  *d_diff =
      std::clamp((-j[2] * height_error_m + j[0] * velocity_error_m_s) / det, -max_step, max_step);
  return true;
}

}  // namespace

fuzzy::RuleTraining TrainRule(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const HoppingParameters& parameters,
                              const fuzzy::FuzzyInputs& premise, const fuzzy::FuzzyOutputs& seed,
                              fuzzy::FuzzyOutputs* outputs, OutputSensitivity* sensitivity) {
  const TrainingParameters& t = parameters.training;
  const double desired_height_m = premise.height_m + premise.delta_height_m;
  const double desired_velocity_m_s = premise.velocity_m_s + premise.delta_velocity_m_s;
  OutputSensitivity& j = *sensitivity;
  fuzzy::RuleTraining record;
  // One test hop at these outputs; false if it failed (a fall, no TOF).
  const auto hop_at = [&](const fuzzy::FuzzyOutputs& out, double* h, double* v) {
    const fuzzy::ThrustAngles thrust = fuzzy::ToThrustAngles(out);
    const TestHopResult hop =
        RunTestHop(model, integrator, parameters, {premise.height_m, premise.velocity_m_s},
                   {thrust.thigh_motor_rad, thrust.shank_motor_rad});
    ++record.iterations;
    if (!hop.outcome) return false;
    *h = hop.outcome->height_m;
    *v = hop.outcome->velocity_m_s;
    return true;
  };
  fuzzy::FuzzyOutputs estimate = seed;
  bool sensitivity_fresh = false;  // measured at this estimate's neighbourhood
  while (record.iterations < t.max_iterations) {
    double h = 0, v = 0;
    if (!hop_at(estimate, &h, &v)) break;  // a failed hop ends the rule's training
    record.height_error_m = desired_height_m - h;
    record.velocity_error_m_s = desired_velocity_m_s - v;
    if (std::abs(record.height_error_m) < t.height_tolerance_m &&
        std::abs(record.velocity_error_m_s) < t.velocity_tolerance_m_s) {
      record.converged = true;
      break;
    }
    double d_comm = t.height_weight_rad_m * record.height_error_m;
    double d_diff = -t.velocity_weight_rad_m_s * record.velocity_error_m_s;
    if (t.accelerated) {
      if (!sensitivity_fresh && record.iterations + 2 <= t.max_iterations) {
        // The sensitivity by finite differences: one test hop per output, a small step off.
        double hc = 0, vc = 0, hd = 0, vd = 0;
        const double delta = t.finite_difference_motor_rad;
        fuzzy::FuzzyOutputs comm_off = estimate, diff_off = estimate;
        comm_off.thrust_comm_motor_rad += delta;
        diff_off.thrust_diff_motor_rad += delta;
        if (hop_at(comm_off, &hc, &vc) && hop_at(diff_off, &hd, &vd)) {
          j = {(hc - h) / delta, (hd - h) / delta, (vc - v) / delta, (vd - v) / delta};
          sensitivity_fresh = true;
        }
      }
      double step_comm = 0, step_diff = 0;
      if (NewtonStep(j, record.height_error_m, record.velocity_error_m_s, t.max_step_motor_rad,
                     &step_comm, &step_diff)) {
        d_comm = step_comm;
        d_diff = step_diff;
      }
      // A large step leaves the neighbourhood the sensitivity was measured in.
      if (std::abs(d_comm) + std::abs(d_diff) > 4 * t.finite_difference_motor_rad) {
        sensitivity_fresh = false;
      }
    }
    estimate.thrust_comm_motor_rad += d_comm;
    estimate.thrust_diff_motor_rad += d_diff;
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
  // The sensitivity each trained rule ends with, the start of the rules seeded from it.
  std::vector<OutputSensitivity> sensitivity(static_cast<std::size_t>(rulebase.size()),
                                             ThesisSensitivity(parameters.training));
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
      OutputSensitivity rule_sensitivity =
          parent < 0 ? ThesisSensitivity(parameters.training) : sensitivity[parent];
      lock.unlock();
      fuzzy::FuzzyOutputs outputs;
      const fuzzy::RuleTraining record =
          TrainRule(model, integrator, parameters, premise, seed, &outputs, &rule_sensitivity);
      lock.lock();
      sensitivity[rule] = rule_sensitivity;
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
