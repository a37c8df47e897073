#include "tuner/job_problem.hpp"

#include <cmath>
#include <cstdio>

#include "control/fuzzy/atomic_file.hpp"
#include "control/jump/jump_parameters.hpp"
#include "plant/plant_config.hpp"
#include "tuner/jump_tuning.hpp"

namespace kurmet::tuner {
namespace {

nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

double Metric(const Evaluation& e, const std::string& name) {
  for (const auto& [n, v] : e.metrics) {
    if (n == name) return v;
  }
  return std::nan("");
}

// FNV-1a over the parts, each followed by its length so that no two lists of parts join
// into the same bytes.
class Digest {
 public:
  void Add(const std::string& part) {
    for (unsigned char c : part + "#" + std::to_string(part.size()) + "#") {
      h_ = (h_ ^ c) * 0x100000001b3ULL;
    }
  }
  std::string Hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h_));
    return text;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

JobProblem MakeJumpProblem(const JobSpec& spec, const JobEnvironment& env) {
  JumpTuningSettings settings;
  Digest digest;
  digest.Add(spec.kind);
  std::string plant_path;
  try {
    plant_path =
        env.plant_path.empty() ? plant::DefaultPlantConfigPath(env.config_dir) : env.plant_path;
    digest.Add(control::fuzzy::ReadWholeFile(plant_path));
    // The server's plant first: its failure is not the request's.
    settings.model =
        std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(plant_path, env.plant_set));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("the server's plant does not load: ") + e.what());
  }
  std::vector<std::string> plant_set = env.plant_set;
  plant_set.insert(plant_set.end(), spec.plant_set.begin(), spec.plant_set.end());
  for (const std::string& s : plant_set) digest.Add(s);
  if (!spec.plant_set.empty()) {
    try {
      settings.model =
          std::make_shared<const plant::PlantModel>(plant::LoadPlantModel(plant_path, plant_set));
    } catch (const std::exception& e) {
      throw InvalidJob("plant_set", e.what());
    }
  }
  settings.integrator = plant::NamedIntegrator(env.integrator);
  digest.Add(env.integrator);
  const auto hopping_path = control::DefaultHoppingConfigPath(env.config_dir);
  settings.hopping = control::LoadHoppingParameters(hopping_path);
  digest.Add(control::fuzzy::ReadWholeFile(hopping_path));
  try {
    if (spec.params_yaml.empty()) {
      const auto path = control::DefaultJumpParametersPath(env.config_dir);
      settings.baseline = control::LoadJumpParameters(path);
      digest.Add(control::fuzzy::ReadWholeFile(path));
    } else {
      settings.baseline = control::ParseJumpParameters(spec.params_yaml, "params_yaml");
      digest.Add(spec.params_yaml);
    }
  } catch (const std::exception& e) {
    throw InvalidJob("params_yaml", e.what());
  }
  auto problem = std::make_shared<const JumpTuningProblem>(settings);
  JobProblem jp;
  jp.fingerprint = digest.Hex();
  jp.add_to_result = [problem, spec](const OptimiseResult& r, nlohmann::json& out) {
    // Table 5.1 (or the given baseline) evaluated the same way, for the comparison.
    const Evaluation baseline = problem->Evaluate(problem->start(), 0);
    out["primary_height_m"] = Number(Metric(r.best.evaluation, "primary_height_m"));
    out["baseline_primary_height_m"] = Number(Metric(baseline, "primary_height_m"));
    out["baseline_constraints_ok"] = baseline.ok && Violation(baseline) <= 0.0;
    out["params_yaml"] =
        r.feasible
            ? control::JumpParametersToYaml(
                  problem->ParametersAt(r.best.x),
                  "Jump parameters tuned by a kurmet tuner job (" + spec.optimiser.algorithm +
                      ", " + std::to_string(r.evaluations) + " evaluations, seed " +
                      std::to_string(spec.optimiser.seed) + "): primary TOF " +
                      std::to_string(Metric(r.best.evaluation, "primary_height_m")) +
                      " m, every constraint satisfied.")
            : std::string();
  };
  jp.problem = problem;
  return jp;
}

}  // namespace

JobProblem MakeJobProblem(const JobSpec& spec, const JobEnvironment& environment) {
  CheckJobSpec(spec);
  return MakeJumpProblem(spec, environment);  // the only kind so far (CheckJobSpec)
}

nlohmann::json JobResult(const JobProblem& jp, const OptimiseResult& r) {
  nlohmann::json out;
  const std::vector<std::string> names = jp.problem->parameter_names();
  const std::vector<std::string> constraints = jp.problem->constraint_names();
  out["evaluations"] = r.evaluations;
  out["stop_reason"] = r.stop_reason;
  out["constraints_ok"] = r.feasible;
  out["best_index"] = r.best.index;
  out["best_objective"] = Number(r.best.evaluation.objective);
  // Arrays of [name, value], in the problem's order.
  out["best_params"] = nlohmann::json::array();
  for (std::size_t i = 0; i < names.size() && i < r.best.x.size(); ++i) {
    out["best_params"].push_back({names[i], r.best.x[i]});
  }
  out["constraints"] = nlohmann::json::array();
  for (std::size_t k = 0; k < constraints.size() && r.best.evaluation.ok; ++k) {
    out["constraints"].push_back({constraints[k], Number(r.best.evaluation.constraints[k])});
  }
  out["metrics"] = nlohmann::json::array();
  for (const auto& [name, value] : r.best.evaluation.metrics) {
    out["metrics"].push_back({name, Number(value)});
  }
  if (jp.add_to_result && r.evaluations > 0) jp.add_to_result(r, out);
  return out;
}

}  // namespace kurmet::tuner
