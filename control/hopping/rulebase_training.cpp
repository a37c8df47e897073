#include "control/hopping/rulebase_training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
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
                              fuzzy::FuzzyOutputs* outputs, OutputSensitivity* sensitivity,
                              const std::optional<HopThrust>& warm_up) {
  const TrainingParameters& t = parameters.training;
  // From a static start the targets are the premise's; after a warm-up hop, the TOF it ends
  // in (the same for every test hop of the rule) plus the premise's changes.
  double desired_height_m = premise.height_m + premise.delta_height_m;
  double desired_velocity_m_s = premise.velocity_m_s + premise.delta_velocity_m_s;
  OutputSensitivity& j = *sensitivity;
  fuzzy::RuleTraining record;
  // The test hops differ only in their thrust: the run up to their touchdown is made once.
  const TestHopsFromOneStart test_hops(model, integrator, parameters,
                                       {premise.height_m, premise.velocity_m_s, warm_up});
  // One test hop at these outputs; false if it failed (a fall, no TOF).
  const auto hop_at = [&](const fuzzy::FuzzyOutputs& out, double* h, double* v) {
    const fuzzy::ThrustAngles thrust = fuzzy::ToThrustAngles(out);
    const TestHopResult hop = test_hops.Run({thrust.thigh_motor_rad, thrust.shank_motor_rad});
    ++record.iterations;
    if (!hop.outcome) return false;
    if (hop.warm_up) {
      desired_height_m = hop.warm_up->height_m + premise.delta_height_m;
      desired_velocity_m_s = hop.warm_up->velocity_m_s + premise.delta_velocity_m_s;
    }
    *h = hop.outcome->height_m;
    *v = hop.outcome->velocity_m_s;
    return true;
  };
  fuzzy::FuzzyOutputs estimate = seed;
  // A rule that does not converge keeps the outputs of its best test hop (the errors in units
  // of the tolerances), not wherever the last update left them.
  fuzzy::FuzzyOutputs best = seed;
  double best_score = std::numeric_limits<double>::infinity();
  bool sensitivity_fresh = false;  // measured at this estimate's neighbourhood
  const int max_iterations = warm_up ? t.hopping_start_max_iterations : t.max_iterations;
  while (record.iterations < max_iterations) {
    double h = 0, v = 0;
    if (!hop_at(estimate, &h, &v)) break;  // a failed hop ends the rule's training
    const double eh = desired_height_m - h;
    const double ev = desired_velocity_m_s - v;
    const double score = std::hypot(eh / t.height_tolerance_m, ev / t.velocity_tolerance_m_s);
    if (score < best_score) {
      best_score = score;
      best = estimate;
      record.height_error_m = eh;
      record.velocity_error_m_s = ev;
    }
    if (std::abs(eh) < t.height_tolerance_m && std::abs(ev) < t.velocity_tolerance_m_s) {
      record.converged = true;
      break;
    }
    double d_comm = t.height_weight_rad_m * eh;
    double d_diff = -t.velocity_weight_rad_m_s * ev;
    if (t.accelerated) {
      if (!sensitivity_fresh && record.iterations + 2 <= max_iterations) {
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
      if (NewtonStep(j, eh, ev, t.max_step_motor_rad, &step_comm, &step_diff)) {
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
  *outputs = record.converged ? estimate : best;
  return record;
}

namespace {

/// How one rule of a pass is trained: from its seed and starting sensitivity, setting its
/// outputs and learnt sensitivity.
struct RuleJob {
  fuzzy::FuzzyOutputs seed;
  OutputSensitivity sensitivity;
  std::optional<HopThrust> warm_up;
};

/// One training pass over the rules: a rule becomes ready when the rule it depends on
/// (depends_on[rule], -1 for none) is trained; make_job gives its seed from the rulebase as
/// it stands then. Ready rules run on the threads, so the result does not depend on their
/// number.
/// Returns false when options.cancelled stopped it before every rule was trained; an
/// exception of a worker (a hook's) comes out once every worker has stopped.
bool RunTrainingPass(const std::shared_ptr<const plant::PlantModel>& model,
                     const plant::IntegratorSettings& integrator,
                     const HoppingParameters& parameters, const std::vector<int>& depends_on,
                     const std::function<RuleJob(int rule, const fuzzy::Rulebase&,
                                                 const std::vector<OutputSensitivity>&)>& make_job,
                     int pass, const TrainingOptions& options, int threads,
                     const std::function<void(int rule, int test_hops)>& on_rule,
                     fuzzy::Rulebase* rulebase, std::vector<OutputSensitivity>* sensitivity) {
  const int total = rulebase->size();
  std::vector<std::vector<int>> dependants(static_cast<std::size_t>(total));
  std::deque<int> ready;
  for (int rule = 0; rule < total; ++rule) {
    if (depends_on[rule] < 0) {
      ready.push_back(rule);
    } else {
      dependants[depends_on[rule]].push_back(rule);
    }
  }
  std::mutex mutex;
  std::condition_variable ready_changed;
  int done = 0;
  bool stopped = false;
  std::exception_ptr error;  // the first a worker met (a hook's: the job's store failed)
  auto work = [&](std::unique_lock<std::mutex>& lock) {
    while (true) {
      ready_changed.wait(lock, [&] { return !ready.empty() || done == total || stopped; });
      if (done == total || stopped) return;
      if (options.cancelled && options.cancelled()) {
        stopped = true;
        ready_changed.notify_all();
        return;
      }
      const int rule = ready.front();
      ready.pop_front();
      RuleJob job = make_job(rule, *rulebase, *sensitivity);
      const fuzzy::FuzzyInputs premise = rulebase->RuleCentre(rulebase->Index(rule));
      std::optional<TrainedRule> found;
      if (options.recorded) found = options.recorded(pass, rule);
      fuzzy::FuzzyOutputs outputs;
      fuzzy::RuleTraining record;
      if (found) {
        outputs = found->outputs;
        record = found->training;
        job.sensitivity = found->sensitivity;
      } else {
        lock.unlock();
        record = TrainRule(model, integrator, parameters, premise, job.seed, &outputs,
                           &job.sensitivity, job.warm_up);
        lock.lock();
        if (options.on_trained) options.on_trained(pass, rule, {outputs, record, job.sensitivity});
      }
      fuzzy::Rule& r = rulebase->mutable_rule(rule);
      // A pass in which no test hop of the rule succeeded (the warm-up hop fell, say) leaves
      // the rule as the pass before left it, its record too.
      const bool no_hop = !std::isfinite(record.height_error_m);
      if (!(no_hop && r.training)) {
        (*sensitivity)[rule] = job.sensitivity;
        r.outputs = outputs;
        r.training = record;
      }
      ++done;
      for (int next : dependants[rule]) ready.push_back(next);
      on_rule(rule, record.iterations);
      ready_changed.notify_all();
    }
  };
  auto worker = [&] {
    std::unique_lock lock(mutex);
    try {
      work(lock);
    } catch (...) {
      // Never out of the thread (that would end the process): the others stop after their
      // rule and the training rethrows it.
      if (!lock.owns_lock()) lock.lock();
      if (!error) error = std::current_exception();
      stopped = true;
      ready_changed.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return done == total;
}

}  // namespace

fuzzy::Rulebase TrainRulebase(const std::shared_ptr<const plant::PlantModel>& model,
                              const plant::IntegratorSettings& integrator,
                              const HoppingParameters& parameters, const TrainingOptions& options,
                              TrainingSummary* summary) {
  fuzzy::MembershipCentres centres;
  centres.centres = parameters.centres;
  fuzzy::Rulebase rulebase(centres);
  const TrainingPlan plan = MakeTrainingPlan(rulebase);
  const TrainingParameters& t = parameters.training;
  // The sensitivity each trained rule ends with, the start of the rules seeded from it.
  std::vector<OutputSensitivity> sensitivity(static_cast<std::size_t>(rulebase.size()),
                                             ThesisSensitivity(t));
  const int passes = t.hopping_start_pass ? 2 : 1;
  const int total = static_cast<int>(plan.order.size()) * passes;
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  if (threads < 1) threads = 1;

  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  int done = 0;  // over every pass
  int test_hops = 0;
  int pass = 1;
  double pass_start_s = 0;                         // elapsed when this pass started
  const auto on_rule = [&](int, int iterations) {  // under the pass' lock
    ++done;
    test_hops += iterations;
    if (!options.on_progress) return;
    TrainingProgress progress;
    progress.pass = pass;
    progress.passes = passes;
    const int pass_done = done - (pass - 1) * rulebase.size();
    progress.rules_done = pass_done;
    progress.rules_total = rulebase.size();
    progress.test_hops = test_hops;
    progress.elapsed_s = elapsed_s();
    // At this pass' pace: a pass does not predict the next (the second's rules take a third
    // of the first's test hops).
    progress.eta_s = (progress.elapsed_s - pass_start_s) / pass_done * (total - done);
    options.on_progress(progress);
  };

  // Pass 1 (Table 3.4): static starts, each rule seeded from its parent in the plan.
  bool completed = RunTrainingPass(
      model, integrator, parameters, plan.parent,
      [&](int rule, const fuzzy::Rulebase& rb, const std::vector<OutputSensitivity>& sens) {
        const int parent = plan.parent[rule];
        if (parent < 0) {
          return RuleJob{
              {t.first_rule_comm_motor_rad, t.first_rule_diff_motor_rad}, ThesisSensitivity(t), {}};
        }
        return RuleJob{rb.rule(parent).outputs, sens[parent], {}};
      },
      1, options, threads, on_rule, &rulebase, &sensitivity);

  if (completed && t.hopping_start_pass) {
    // Pass 2: every rule again from its own first result, after a warm-up hop with the first
    // rulebase's thrust for holding (h_o, v_o); the rules no longer depend on each other.
    const fuzzy::Rulebase first = rulebase;
    pass = 2;
    pass_start_s = elapsed_s();
    completed = RunTrainingPass(
        model, integrator, parameters, std::vector<int>(plan.parent.size(), -1),
        [&](int rule, const fuzzy::Rulebase&, const std::vector<OutputSensitivity>& sens) {
          fuzzy::FuzzyInputs hold = first.RuleCentre(first.Index(rule));
          hold.delta_height_m = 0;
          hold.delta_velocity_m_s = 0;
          const fuzzy::ThrustAngles warm = fuzzy::ToThrustAngles(fuzzy::Infer(first, hold).outputs);
          return RuleJob{first.rule(rule).outputs, sens[rule],
                         HopThrust{warm.thigh_motor_rad, warm.shank_motor_rad}};
        },
        2, options, threads, on_rule, &rulebase, &sensitivity);
  }

  if (summary) {
    *summary = TrainingSummary{};
    summary->cancelled = !completed;
    summary->rules = rulebase.size();
    summary->test_hops = test_hops;
    summary->elapsed_s = elapsed_s();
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
