#include "clients/common/tune_jump.hpp"

#include <unistd.h>

#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "clients/common/sequence_output.hpp"
#include "control/fuzzy/atomic_file.hpp"
#include "tuner/jump_tuning.hpp"
#include "tuner/optimiser.hpp"

namespace kurmet::clients {
namespace {

double Metric(const tuner::Evaluation& e, const std::string& name) {
  for (const auto& [n, v] : e.metrics) {
    if (n == name) return v;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void AddTuneJumpOptions(CLI::App& command, TuneJumpOptions& o) {
  command.add_option("--algorithm", o.algorithm, "NLopt algorithm")
      ->capture_default_str()
      ->check(CLI::IsMember(tuner::Algorithms()));
  command.add_option("--max-evals", o.max_evaluations, "Evaluations at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  command.add_option("--max-seconds", o.max_seconds, "Wall time at most (s; 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  command.add_option("--seed", o.seed, "Seed of the run (global algorithms)")
      ->capture_default_str();
  command
      .add_option("--params", o.params_path,
                  "Baseline jump parameters (default: configs/jump/table-5-1.yaml)")
      ->type_name("FILE");
  command.add_option("--out", o.out_path, "Write the best safe jump parameters here (YAML)")
      ->required()
      ->type_name("FILE");
}

int RunTuneJump(const std::string& program, const TuneJumpOptions& o, const PlantOptions& plant) {
  tuner::JumpTuningSettings settings;
  std::string baseline_path = o.params_path;
  try {
    settings.model = plant.Load();
    settings.integrator = plant::NamedIntegrator("default");
    settings.hopping =
        control::LoadHoppingParameters(control::DefaultHoppingConfigPath(plant.config_dir));
    if (baseline_path.empty()) {
      baseline_path = control::DefaultJumpParametersPath(plant.config_dir).string();
    }
    settings.baseline = control::LoadJumpParameters(baseline_path);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitUsage;
  }
  const tuner::JumpTuningProblem problem(settings);
  const tuner::Evaluation baseline = problem.Evaluate(problem.start(), 0);
  tuner::OptimiserSettings os;
  os.algorithm = o.algorithm;
  os.max_evaluations = o.max_evaluations;
  os.max_seconds = o.max_seconds;
  os.seed = o.seed;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  tuner::OptimiseResult r;
  try {
    r = tuner::Optimise(
        problem, os,
        [&](const tuner::EvaluationRecord& latest, const tuner::EvaluationRecord& best) {
          if (!terminal && latest.index % 50 != 0) return;
          std::cerr << (terminal ? "\r" : "") << "evaluation " << latest.index << " of "
                    << o.max_evaluations << ", best primary " << std::fixed << std::setprecision(3)
                    << Metric(best.evaluation, "primary_height_m") << " m"
                    << (tuner::Violation(best.evaluation) <= os.constraint_tolerance ? " (safe)"
                                                                                     : " (unsafe)")
                    << (terminal ? "   " : "\n") << std::flush;
          std::cerr.unsetf(std::ios::floatfield);
        });
    if (terminal) std::cerr << "\n";
  } catch (const std::invalid_argument& e) {  // the settings, before any evaluation
    std::cerr << program << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {  // an evaluation's own failure
    std::cerr << program << ": " << e.what() << "\n";
    return kExitError;
  }
  if (r.evaluations == 0) {
    std::cerr << program << ": no evaluation ran (" << r.stop_reason << ")\n";
    return kExitError;
  }
  const std::vector<std::string> names = problem.parameter_names();
  const std::vector<std::string> constraints = problem.constraint_names();
  bool written = false;
  if (r.feasible) {
    try {
      control::fuzzy::WriteFileAtomically(
          o.out_path,
          control::JumpParametersToYaml(
              problem.ParametersAt(r.best.x),
              "Jump parameters tuned by kurmetctl tune jump (" + o.algorithm + ", " +
                  std::to_string(r.evaluations) + " evaluations, seed " + std::to_string(o.seed) +
                  ") from " +
                  (o.params_path.empty() ? "configs/jump/table-5-1.yaml" : o.params_path) +
                  ":\nprimary TOF " +
                  std::to_string(Metric(r.best.evaluation, "primary_height_m")) +
                  " m, every constraint satisfied."));
      written = true;
    } catch (const std::exception& e) {
      std::cerr << program << ": " << e.what() << "\n";
      return kExitError;
    }
  }
  if (o.json) {
    nlohmann::json j;
    j["algorithm"] = o.algorithm;
    j["evaluations"] = r.evaluations;
    j["stop_reason"] = r.stop_reason;
    j["constraints_ok"] = r.feasible;
    j["best_objective"] = JsonNumber(r.best.evaluation.objective);
    j["primary_height_m"] = JsonNumber(Metric(r.best.evaluation, "primary_height_m"));
    j["baseline_primary_height_m"] = JsonNumber(Metric(baseline, "primary_height_m"));
    j["recovery_tof_height_m"] = JsonNumber(Metric(r.best.evaluation, "recovery_tof_height_m"));
    for (std::size_t i = 0; i < names.size(); ++i) j["best_params"][names[i]] = r.best.x[i];
    for (std::size_t k = 0; k < constraints.size() && r.best.evaluation.ok; ++k) {
      j["constraints"][constraints[k]] = JsonNumber(r.best.evaluation.constraints[k]);
    }
    j["out"] = written ? nlohmann::json(o.out_path) : nlohmann::json();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "tune jump: " << o.algorithm << ", " << r.evaluations << " evaluations ("
              << r.stop_reason << ")\n\n"
              << std::left << std::setw(34) << "" << std::right << std::setw(12) << "baseline"
              << std::setw(12) << "best"
              << "\n";
    const auto row = [&](const std::string& name, double a, double b) {
      std::cout << std::left << std::setw(34) << name << std::right << std::fixed
                << std::setprecision(4) << std::setw(12) << a << std::setw(12) << b << "\n";
    };
    for (const char* m : {"primary_height_m", "recovery_tof_height_m", "peak_current_a",
                          "smallest_joint_margin_rad"}) {
      row(m, Metric(baseline, m), Metric(r.best.evaluation, m));
    }
    for (std::size_t k = 0; k < constraints.size(); ++k) {
      row("constraint " + constraints[k] + " (<= 0)", baseline.ok ? baseline.constraints[k] : NAN,
          r.best.evaluation.ok ? r.best.evaluation.constraints[k] : NAN);
    }
    const std::vector<double> start = problem.start();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (r.best.x[i] != start[i]) row(names[i], start[i], r.best.x[i]);
    }
    std::cout.unsetf(std::ios::floatfield);
    std::cout << "\n"
              << (written ? "safe jump parameters written to " + o.out_path
                          : "no evaluation satisfied every constraint; nothing written")
              << "\n";
  }
  return written ? kExitOk : kExitError;
}

}  // namespace kurmet::clients
