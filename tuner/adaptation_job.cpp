#include "tuner/adaptation_job.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "control/hopping/fuzzy_hop.hpp"
#include "control/runner.hpp"
#include "plant/simulated_robot.hpp"

namespace kurmet::tuner {
namespace {

constexpr const char* kOffsetPrefix = "offset.";
// The objective of a run without a steady hop (one that fell early): it ranks last.
constexpr double kNoSteadyHopObjective = 1e9;

EvaluationRecord RunRecord(int run, bool completed, const control::HopRunSummary& s,
                           const control::fuzzy::Adaptation& adaptation,
                           const control::fuzzy::Rulebase& rulebase) {
  EvaluationRecord r;
  r.index = run;
  r.x = {static_cast<double>(run)};
  Evaluation& e = r.evaluation;
  e.ok = true;
  e.objective = s.steady_hops > 0 ? s.steady_max_velocity_error_m_s : kNoSteadyHopObjective;
  e.metrics = {{"completed", completed ? 1.0 : 0.0},
               {"hops", static_cast<double>(s.hops)},
               {"steady_hops", static_cast<double>(s.steady_hops)},
               {"steady_max_height_error_m", s.steady_max_height_error_m},
               {"steady_max_velocity_error_m_s", s.steady_max_velocity_error_m_s},
               {"transition_max_velocity_error_m_s", s.transition_max_velocity_error_m_s},
               {"adapted_rules", static_cast<double>(adaptation.adapted_rules())}};
  for (int flat = 0; flat < adaptation.size(); ++flat) {
    if (adaptation.updates(flat) == 0) continue;
    const std::string rule = kOffsetPrefix + control::fuzzy::ToString(rulebase.Index(flat)) + ".";
    const control::fuzzy::FuzzyOutputs o = adaptation.offset(flat);
    e.metrics.emplace_back(rule + "comm", o.thrust_comm_motor_rad);
    e.metrics.emplace_back(rule + "diff", o.thrust_diff_motor_rad);
    e.metrics.emplace_back(rule + "updates", static_cast<double>(adaptation.updates(flat)));
  }
  return r;
}

}  // namespace

std::vector<std::string> AdaptationRunProblem::metric_names() const {
  return {"completed",
          "hops",
          "steady_hops",
          "steady_max_height_error_m",
          "steady_max_velocity_error_m_s",
          "transition_max_velocity_error_m_s",
          "adapted_rules"};
}

Evaluation AdaptationRunProblem::Evaluate(const std::vector<double>&, std::uint64_t) const {
  Evaluation e;
  e.failure = "an adaptation job's runs start from the adaptation the run before left, by the job";
  return e;
}

std::optional<control::fuzzy::Adaptation> AdaptationOf(
    const EvaluationRecord& record, const control::fuzzy::MembershipCentres& centres) {
  if (!record.evaluation.ok || record.x.size() != 1) return std::nullopt;
  control::fuzzy::Adaptation a(centres);
  const control::fuzzy::Rulebase grid(centres);  // rule indices to flat positions
  const auto& m = record.evaluation.metrics;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::string& name = m[i].first;
    if (name.rfind(kOffsetPrefix, 0) != 0) continue;
    // offset.<rule>.comm, then .diff and .updates of the same rule.
    const std::string rule = name.substr(7, name.size() - 7 - 5);
    if (i + 2 >= m.size() || name != kOffsetPrefix + rule + ".comm" ||
        m[i + 1].first != kOffsetPrefix + rule + ".diff" ||
        m[i + 2].first != kOffsetPrefix + rule + ".updates") {
      return std::nullopt;
    }
    control::fuzzy::RuleIndex index;
    if (rule.size() != index.digit.size()) return std::nullopt;
    for (std::size_t d = 0; d < rule.size(); ++d) index.digit[d] = rule[d] - '0';
    try {
      a.Set(grid.Flat(index), {m[i].second, m[i + 1].second}, static_cast<int>(m[i + 2].second));
    } catch (const std::out_of_range&) {
      return std::nullopt;
    }
    i += 2;
  }
  return a;
}

OptimiseResult RunAdaptationJob(const AdaptationJobSettings& s, const OptimiseHooks& hooks,
                                control::fuzzy::Adaptation* adaptation) {
  *adaptation = *s.start;
  OptimiseResult result;
  for (const EvaluationRecord& r : hooks.recorded) {
    auto recorded = AdaptationOf(r, s.rulebase->centres());
    if (!recorded || r.index != result.evaluations + 1) {
      throw std::runtime_error("evaluation " + std::to_string(r.index) +
                               " of the record is not this job's run");
    }
    *adaptation = std::move(*recorded);
    if (hooks.progress) hooks.progress(r, r);
    result.best = r;
    ++result.evaluations;
  }
  control::FuzzyHopSettings hopping;
  hopping.profile = s.profile;
  hopping.start_height_m = s.start_height_m;
  hopping.adapt = true;
  result.stop_reason = "completed";
  for (int run = result.evaluations + 1; run <= s.runs; ++run) {
    if (hooks.cancelled && hooks.cancelled()) {
      result.stop_reason = "cancelled";
      break;
    }
    const auto start = std::chrono::steady_clock::now();
    control::FuzzyHopController hop(s.parameters, *s.model, *s.rulebase, *adaptation, hopping);
    plant::SimulatedRobot robot(s.model, s.integrator);
    control::RunHooks run_hooks;
    run_hooks.stop_requested = [&] { return hooks.cancelled && hooks.cancelled(); };
    const control::RunResult ran = control::RunController(robot, *s.model, hop, run_hooks);
    if (ran.end == control::RunResult::End::kStopped) {
      result.stop_reason = "cancelled";  // the run cut short is not recorded
      break;
    }
    *adaptation = hop.adaptation();
    EvaluationRecord r = RunRecord(run, ran.end == control::RunResult::End::kCompleted,
                                   control::SummarizeHops(hop.hops()), *adaptation, *s.rulebase);
    r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (hooks.finished) hooks.finished(r);
    if (hooks.progress) hooks.progress(r, r);
    result.best = r;
    ++result.evaluations;
  }
  result.feasible = true;
  return result;
}

}  // namespace kurmet::tuner
