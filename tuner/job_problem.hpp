// A job's problem, built from its spec on the job's own in-process simulated robot (the
// server's robot stays free for sequences), and what the job's result adds for its kind.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tuner/job_spec.hpp"
#include "tuner/problem.hpp"

namespace kurmet::tuner {

/// Where the server's configuration is: the jobs' plants and state machines come from it.
struct JobEnvironment {
  std::filesystem::path config_dir;  // empty: as plant/config_location.hpp finds it
  std::string plant_path;            // empty: plant/kurmet.yaml in the configs directory
  std::vector<std::string> plant_set;
  std::string integrator = "default";
  // The MPI backend: the launcher and its options, and the kurmet-worker program.
  std::vector<std::string> mpi_launcher = {"mpirun"};
  std::string worker_path;
};

struct JobProblem {
  std::shared_ptr<const Problem> problem;
  /// A digest (FNV-1a, hex) of every input the problem was built from: the kind, the plant
  /// file's text and every override, the integrator, the state machine's and the baseline's
  /// files. The same on every start while they stay the same.
  std::string fingerprint;
  /// The kind's own entries of the result (jump: primary_height_m,
  /// baseline_primary_height_m, params_yaml when the best is safe; hop:
  /// thrust_at_reference_motor_rad, stable_height_span_m, their baseline_ values,
  /// params_yaml when the best is safe; train: rules, rules_converged, test_hops,
  /// unconverged_rules, rulebase_json).
  std::function<void(const OptimiseResult& result, nlohmann::json& out)> add_to_result;
  /// The spec's optimiser.extra_objectives: what a multi-objective result's Pareto front
  /// reports beside the objective.
  std::vector<std::string> extra_objectives;
  /// A kind that is not a search (train): what runs in place of Optimise(problem, ...), with
  /// the job's hooks; and how many evaluations it makes (the job's max_evaluations).
  std::function<OptimiseResult(const OptimiseHooks& hooks)> run;
  int evaluations_total = 0;  // 0: the spec's max_evaluations
};

/// The most Pareto points a job's result keeps (a front can have thousands): those of
/// least objective; pareto_front_total says how many the whole front had.
inline constexpr std::size_t kMaxResultParetoPoints = 1000;

/// Throws InvalidJob naming the spec field (params_yaml, plant_set, ...) when the kind's
/// inputs do not load (extra_objectives: one names a metric the kind's problem does not
/// declare, Problem::metric_names), std::runtime_error when the server's own (its plant, its
/// configs) do not.
JobProblem MakeJobProblem(const JobSpec& spec, const JobEnvironment& environment);

/// The result every kind shares: evaluations, stop_reason, constraints_ok, best_index,
/// best_objective, and best_params, constraints and metrics as arrays of [name, value] in
/// the problem's order (a value that is not a number is null); a multi-objective run's
/// front, when it has one: pareto_front_total and pareto_front, at most
/// kMaxResultParetoPoints of {"index", "params": [[name, value], ...], "objectives":
/// [["objective", value], [metric, value], ...]} in ascending objective (each extra
/// objective by its metric's name, its value as the problem reported it: a maximised one is
/// not negated); then the kind's own entries.
nlohmann::json JobResult(const JobProblem& problem, const OptimiseResult& result);

}  // namespace kurmet::tuner
