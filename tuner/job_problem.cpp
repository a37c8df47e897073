#include "tuner/job_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "control/jump/jump_parameters.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_yaml_edit.hpp"
#include "tuner/calibration.hpp"
#include "tuner/jump_tuning.hpp"
#include "tuner/pareto_front.hpp"

namespace kurmet::tuner {
namespace {

nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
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

// The job's plant: the server's file with the server's overrides, then the spec's (their
// failure is the request's), each part added to the digest.
struct JobPlant {
  std::string text;                    // the server's plant file
  std::vector<std::string> plant_set;  // the server's overrides, then the spec's
  plant::PlantParameters parameters;
};

JobPlant LoadJobPlant(const JobSpec& spec, const JobEnvironment& env, Digest& digest) {
  JobPlant jp;
  std::string plant_path;
  try {
    plant_path =
        env.plant_path.empty() ? plant::DefaultPlantConfigPath(env.config_dir) : env.plant_path;
    jp.text = control::fuzzy::ReadWholeFile(plant_path);
    digest.Add(jp.text);
    // The server's plant first: its failure is not the request's.
    jp.parameters = plant::ParsePlantParameters(jp.text, plant_path, env.plant_set);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("the server's plant does not load: ") + e.what());
  }
  jp.plant_set = env.plant_set;
  jp.plant_set.insert(jp.plant_set.end(), spec.plant_set.begin(), spec.plant_set.end());
  for (const std::string& s : jp.plant_set) digest.Add(s);
  if (!spec.plant_set.empty()) {
    try {
      jp.parameters = plant::ParsePlantParameters(jp.text, plant_path, jp.plant_set);
    } catch (const std::exception& e) {
      throw InvalidJob("plant_set", e.what());
    }
  }
  return jp;
}

JobProblem MakeJumpProblem(const JobSpec& spec, const JobEnvironment& env) {
  JumpTuningSettings settings;
  Digest digest;
  digest.Add(spec.kind);
  settings.model = std::make_shared<const plant::PlantModel>(
      plant::BuildPlantModel(LoadJobPlant(spec, env, digest).parameters));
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
  settings.launches.clear();
  for (const std::string& name : spec.launches) {
    const auto launch = control::ParseJumpLaunch(name);
    if (!launch) {
      throw InvalidJob("launches",
                       "'" + name.substr(0, 40) + "' is not one of drop, ground, hopping");
    }
    settings.launches.push_back(*launch);
    digest.Add(name);
  }
  if (settings.launches.empty()) settings.launches = {control::JumpLaunch::kDrop};
  if (std::find(settings.launches.begin(), settings.launches.end(),
                control::JumpLaunch::kHopping) != settings.launches.end()) {
    // The hopping launch hops on the server's shipped rulebase, unadapted.
    const auto path = plant::FindConfigFile(control::kShippedRulebaseFile, env.config_dir);
    settings.rulebase =
        std::make_shared<const control::fuzzy::Rulebase>(control::fuzzy::ReadRulebaseFile(path));
    settings.adaptation =
        std::make_shared<const control::fuzzy::Adaptation>(settings.rulebase->centres());
    digest.Add(control::fuzzy::ReadWholeFile(path));
  }
  std::shared_ptr<const JumpTuningProblem> problem;
  try {
    problem = std::make_shared<const JumpTuningProblem>(settings);
  } catch (const std::invalid_argument& e) {
    std::string message = e.what();  // "launches: ...": InvalidJob names the field itself
    if (message.rfind("launches: ", 0) == 0) message.erase(0, 10);
    throw InvalidJob("launches", message);
  }
  JobProblem jp;
  jp.fingerprint = digest.Hex();
  jp.add_to_result = [problem, spec](const OptimiseResult& r, nlohmann::json& out) {
    // Table 5.1 (or the given baseline) evaluated the same way, for the comparison.
    const Evaluation baseline = problem->Evaluate(problem->start(), 0);
    out["primary_height_m"] = Number(MetricValue(r.best.evaluation, "primary_height_m"));
    out["baseline_primary_height_m"] = Number(MetricValue(baseline, "primary_height_m"));
    out["baseline_constraints_ok"] = baseline.ok && Violation(baseline) <= 0.0;
    out["params_yaml"] =
        r.feasible
            ? control::JumpParametersToYaml(
                  problem->ParametersAt(r.best.x),
                  "Jump parameters tuned by a kurmet tuner job (" + spec.optimiser.algorithm +
                      ", " + std::to_string(r.evaluations) + " evaluations, seed " +
                      std::to_string(spec.optimiser.seed) + "): primary TOF " +
                      std::to_string(MetricValue(r.best.evaluation, "primary_height_m")) +
                      " m, every constraint satisfied.")
            : std::string();
  };
  jp.problem = problem;
  return jp;
}

JobProblem MakeCalibrationProblem(const JobSpec& spec, const JobEnvironment& env) {
  const JobSpec::Calibration& c = spec.calibration;
  Digest digest;
  digest.Add(spec.kind);
  JobPlant plant = LoadJobPlant(spec, env, digest);
  CalibrationSettings settings;
  settings.plant = plant.parameters;
  settings.integrator = plant::NamedIntegrator(env.integrator);
  digest.Add(env.integrator);
  settings.drop.torso_height_m = c.torso_height_m;
  settings.drop.thigh_deg = c.thigh_deg;
  settings.drop.shank_deg = c.shank_deg;
  settings.stride = c.stride;
  if (!c.fit.empty()) settings.fit = c.fit;
  for (const std::string& key : settings.fit) digest.Add(key);
  for (double v : {c.torso_height_m, c.thigh_deg, c.shank_deg}) digest.Add(plant::YamlNumber(v));
  digest.Add(std::to_string(c.stride));
  digest.Add(c.log_csv);
  try {
    settings.log = ParseDropLog(c.log_csv, "");  // InvalidJob names log_csv
  } catch (const std::invalid_argument& e) {
    throw InvalidJob("log_csv", e.what());
  }
  std::shared_ptr<const CalibrationProblem> problem;
  try {
    problem = std::make_shared<const CalibrationProblem>(std::move(settings));
  } catch (const InvalidCalibration& e) {
    throw InvalidJob(e);  // its fields are the spec's
  }
  // Ipopt's least squares needs a point, its differences and those at the best.
  const int n = static_cast<int>(problem->parameter_names().size());
  if (spec.optimiser.algorithm == "ipopt" && spec.optimiser.max_evaluations < 2 * n + 1) {
    throw InvalidJob("max_evaluations", std::to_string(spec.optimiser.max_evaluations) +
                                            " is below " + std::to_string(2 * n + 1) +
                                            ", the least an ipopt fit of " + std::to_string(n) +
                                            " parameters needs (a point, its " + std::to_string(n) +
                                            " differences and those at the best)");
  }
  JobProblem jp;
  jp.fingerprint = digest.Hex();
  jp.add_to_result = [problem, plant](const OptimiseResult& r, nlohmann::json& out) {
    if (!r.best.evaluation.ok) return;
    const CalibrationReport report = ReportCalibration(*problem, r);
    nlohmann::json fitted = nlohmann::json::object();
    std::vector<std::pair<std::string, std::string>> edits;
    for (const std::string& entry : plant.plant_set) {
      const std::size_t eq = entry.find('=');
      if (eq != std::string::npos) edits.emplace_back(entry.substr(0, eq), entry.substr(eq + 1));
    }
    for (const FittedParameter& f : report.fitted) {
      fitted[f.key] = {{"value", f.value},
                       {"start", f.start},
                       {"ci95", {Number(f.ci95_low), Number(f.ci95_high)}},
                       {"identifiable", f.identifiable},
                       {"why", f.why}};
      std::erase_if(edits, [&](const auto& e) { return e.first == f.key; });
      edits.emplace_back(f.key, plant::YamlNumber(f.value));
    }
    out["fitted"] = fitted;
    out["residual_rms"] = Number(report.residual_rms);
    out["simulation_noise_rms"] = Number(report.simulation_noise_rms);
    out["plant_yaml"] = "# Calibrated by a kurmet tuner job against a logged drop: " +
                        std::to_string(report.fitted.size()) + " values fitted, residual rms " +
                        plant::YamlNumber(report.residual_rms) + " sensor resolutions.\n" +
                        plant::EditPlantYaml(plant.text, "plant_yaml", edits);
  };
  jp.problem = problem;
  return jp;
}

// The front's first kMaxResultParetoPoints (it is in ascending objective), each with its
// parameters and objectives.
nlohmann::json ParetoPoints(const JobProblem& jp, const OptimiseResult& r) {
  const std::vector<std::string> names = jp.problem->parameter_names();
  nlohmann::json points = nlohmann::json::array();
  for (const int index : r.pareto_front) {
    if (points.size() == kMaxResultParetoPoints) break;
    // Evaluation i is history[i - 1] (a run's history is in index order).
    auto found =
        r.history.begin() + std::clamp<std::ptrdiff_t>(index - 1, 0, std::ssize(r.history));
    if (found == r.history.end() || found->index != index) {
      found = std::find_if(r.history.begin(), r.history.end(),
                           [&](const EvaluationRecord& h) { return h.index == index; });
      if (found == r.history.end()) continue;
    }
    nlohmann::json params = nlohmann::json::array();
    for (std::size_t i = 0; i < names.size() && i < found->x.size(); ++i) {
      params.push_back({names[i], found->x[i]});
    }
    nlohmann::json objectives = nlohmann::json::array();
    objectives.push_back({"objective", Number(found->evaluation.objective)});
    for (const std::string& objective : jp.extra_objectives) {
      const std::string metric = ObjectiveMetric(objective);
      objectives.push_back({metric, Number(MetricValue(found->evaluation, metric))});
    }
    points.push_back({{"index", index}, {"params", params}, {"objectives", objectives}});
  }
  return points;
}

}  // namespace

JobProblem MakeJobProblem(const JobSpec& spec, const JobEnvironment& environment) {
  CheckJobSpec(spec);
  JobProblem jp = spec.kind == "calibrate" ? MakeCalibrationProblem(spec, environment)
                                           : MakeJumpProblem(spec, environment);
  // An objective the problem does not report would fail every evaluation: refused now.
  const std::vector<std::string> metrics = jp.problem->metric_names();
  for (const std::string& objective : spec.optimiser.extra_objectives) {
    const std::string metric = ObjectiveMetric(objective);
    if (!metrics.empty() && std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) {
      std::string names;
      for (const std::string& m : metrics) names += (names.empty() ? "" : ", ") + m;
      throw InvalidJob("extra_objectives", "'" + metric.substr(0, 40) + "' is not a metric " +
                                               spec.kind + " reports: " + names);
    }
  }
  jp.extra_objectives = spec.optimiser.extra_objectives;
  return jp;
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
  if (!r.pareto_front.empty()) {
    out["pareto_front_total"] = r.pareto_front.size();
    out["pareto_front"] = ParetoPoints(jp, r);
  }
  if (jp.add_to_result && r.evaluations > 0) jp.add_to_result(r, out);
  return out;
}

}  // namespace kurmet::tuner
