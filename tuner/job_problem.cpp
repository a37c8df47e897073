#include "tuner/job_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "control/fuzzy/atomic_file.hpp"
#include "control/fuzzy/rulebase_file.hpp"
#include "control/hop_sequence.hpp"
#include "control/jump/jump_parameters.hpp"
#include "plant/config_location.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_yaml_edit.hpp"
#include "tuner/adaptation_job.hpp"
#include "tuner/calibration.hpp"
#include "tuner/hop_tuning.hpp"
#include "tuner/jump_tuning.hpp"
#include "tuner/pareto_front.hpp"
#include "tuner/training_job.hpp"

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

// The job's own simulated robot: the kind, then the plant (LoadJobPlant) and the integrator,
// in the digest.
struct JobRobot {
  std::shared_ptr<const plant::PlantModel> model;
  plant::IntegratorSettings integrator;
};

// What the digest records of an integrator: the settings its name resolves to, so that a job
// recorded under another meaning of "default" does not resume.
std::string IntegratorKey(const plant::IntegratorSettings& s) {
  return s.name + " " + plant::YamlNumber(s.fixed_step_s) + " " + std::to_string(s.ground_substeps);
}

JobRobot LoadJobRobot(const JobSpec& spec, const JobEnvironment& env, Digest& digest) {
  digest.Add(spec.kind);
  JobRobot r;
  r.model = std::make_shared<const plant::PlantModel>(
      plant::BuildPlantModel(LoadJobPlant(spec, env, digest).parameters));
  r.integrator = plant::NamedIntegrator(env.integrator);
  digest.Add(IntegratorKey(r.integrator));
  return r;
}

// The hopping configuration a hop or train job starts from: the spec's params_yaml, else
// the server's (whose failure is not the request's), its text added to the digest.
struct JobHopping {
  std::string text;
  control::HoppingParameters parameters;
};

JobHopping LoadJobHopping(const JobSpec& spec, const JobEnvironment& env, Digest& digest) {
  JobHopping h;
  h.text = spec.params_yaml;
  std::string name = "params_yaml";
  if (h.text.empty()) {
    name = control::DefaultHoppingConfigPath(env.config_dir).string();
    h.text = control::fuzzy::ReadWholeFile(name);
  }
  digest.Add(h.text);
  try {
    h.parameters = control::ParseHoppingParameters(h.text, name);
  } catch (const std::exception& e) {
    if (spec.params_yaml.empty()) {
      throw std::runtime_error(std::string("the server's hopping file does not load: ") + e.what());
    }
    throw InvalidJob("params_yaml", e.what());
  }
  return h;
}

JobProblem MakeJumpProblem(const JobSpec& spec, const JobEnvironment& env) {
  JumpTuningSettings settings;
  Digest digest;
  const JobRobot robot = LoadJobRobot(spec, env, digest);
  settings.model = robot.model;
  settings.integrator = robot.integrator;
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

JobProblem MakeHopProblem(const JobSpec& spec, const JobEnvironment& env) {
  HopTuningSettings settings;
  Digest digest;
  const JobRobot robot = LoadJobRobot(spec, env, digest);
  settings.model = robot.model;
  settings.integrator = robot.integrator;
  JobHopping hopping = LoadJobHopping(spec, env, digest);
  settings.baseline = hopping.parameters;
  const JobSpec::Hop& h = spec.hop;
  settings.objective = h.objective == "range" ? HopObjective::kRange : HopObjective::kEfficiency;
  settings.reference_height_m = h.reference_height_m;
  if (!h.thrust_levels_motor_rad.empty()) {
    settings.thrust_levels_motor_rad = h.thrust_levels_motor_rad;
  }
  digest.Add(h.objective);
  digest.Add(plant::YamlNumber(h.reference_height_m));
  for (double v : settings.thrust_levels_motor_rad) digest.Add(plant::YamlNumber(v));
  const auto problem = std::make_shared<const HopTuningProblem>(settings);
  JobProblem jp;
  jp.fingerprint = digest.Hex();
  jp.add_to_result = [problem, spec, hopping_text = std::move(hopping.text)](
                         const OptimiseResult& r, nlohmann::json& out) {
    // The baseline's state machine evaluated the same way, for the comparison.
    const Evaluation baseline = problem->Evaluate(problem->start(), 0);
    for (const char* m : {"thrust_at_reference_motor_rad", "stable_height_span_m"}) {
      out[m] = Number(MetricValue(r.best.evaluation, m));
      out[std::string("baseline_") + m] = Number(MetricValue(baseline, m));
    }
    out["baseline_constraints_ok"] = baseline.ok && Violation(baseline) <= 0.0;
    out["params_yaml"] = "";
    if (!r.feasible) return;
    std::vector<std::pair<std::string, std::string>> edits;
    for (const auto& [key, value] : problem->FileValuesAt(r.best.x)) {
      edits.emplace_back(key, plant::YamlNumber(value));
    }
    const auto brief = [](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%.4g", v);
      return std::string(text);
    };
    const Evaluation& best = r.best.evaluation;
    const std::string summary =
        spec.hop.objective == "range"
            ? "stable from " + brief(MetricValue(best, "stable_height_low_m")) + " to " +
                  brief(MetricValue(best, "stable_height_high_m")) + " m"
            : brief(MetricValue(best, "thrust_at_reference_motor_rad")) +
                  " motor rad of common thrust at " + brief(spec.hop.reference_height_m) + " m";
    std::string text;
    try {
      text = plant::EditYamlValues(hopping_text, "params_yaml", edits);
      control::ParseHoppingParameters(text, "params_yaml");  // it must load as it is
    } catch (const std::exception& e) {
      out["params_yaml_error"] = e.what();  // the baseline's text is not block mappings
      return;
    }
    out["params_yaml"] = "# The hopping state machine tuned by a kurmet tuner job for " +
                         spec.hop.objective + " (" + spec.optimiser.algorithm + ", " +
                         std::to_string(r.evaluations) + " evaluations, seed " +
                         std::to_string(spec.optimiser.seed) + "):\n# " + summary +
                         ". Train a rulebase for it before hopping on it.\n" + text;
  };
  jp.problem = problem;
  return jp;
}

JobProblem MakeTrainProblem(const JobSpec& spec, const JobEnvironment& env) {
  Digest digest;
  const JobRobot robot = LoadJobRobot(spec, env, digest);
  const control::HoppingParameters parameters = LoadJobHopping(spec, env, digest).parameters;
  const int passes = parameters.training.hopping_start_pass ? 2 : 1;
  int rules = 1;
  for (const auto& c : parameters.centres) rules *= static_cast<int>(c.size());
  JobProblem jp;
  jp.fingerprint = digest.Hex();
  jp.problem = std::make_shared<const RuleRecordProblem>(passes);
  jp.evaluations_total = rules * passes;
  const auto outcome = std::make_shared<TrainingJobOutcome>();
  const int threads = spec.optimiser.workers;
  jp.run = [=](const OptimiseHooks& hooks) {
    return RunTrainingJob(robot.model, robot.integrator, parameters, threads, hooks, outcome.get());
  };
  jp.add_to_result = [outcome](const OptimiseResult&, nlohmann::json& out) {
    const control::TrainingSummary& s = outcome->summary;
    if (!outcome->rulebase) return;
    out["rules"] = s.rules;
    out["rules_converged"] = s.converged;
    out["test_hops"] = s.test_hops;
    nlohmann::json unconverged = nlohmann::json::array();
    for (int flat : s.unconverged) {
      unconverged.push_back(control::fuzzy::ToString(outcome->rulebase->Index(flat)));
    }
    out["unconverged_rules"] = unconverged;
    out["rulebase_json"] = control::fuzzy::RulebaseToJson(*outcome->rulebase);
  };
  return jp;
}

JobProblem MakeAdaptProblem(const JobSpec& spec, const JobEnvironment& env) {
  const JobSpec::Adapt& a = spec.adapt;
  Digest digest;
  const JobRobot robot = LoadJobRobot(spec, env, digest);
  AdaptationJobSettings settings;
  settings.model = robot.model;
  settings.integrator = robot.integrator;
  settings.parameters = LoadJobHopping(spec, env, digest).parameters;
  try {
    std::string rulebase_text = a.rulebase_json;
    if (rulebase_text.empty()) {
      rulebase_text = control::fuzzy::ReadWholeFile(
          plant::FindConfigFile(control::kShippedRulebaseFile, env.config_dir));
    }
    digest.Add(rulebase_text);
    settings.rulebase = std::make_shared<const control::fuzzy::Rulebase>(
        control::fuzzy::ParseRulebaseJson(rulebase_text, "rulebase_json"));
  } catch (const std::exception& e) {
    if (a.rulebase_json.empty()) {
      throw std::runtime_error(std::string("the server's rulebase does not load: ") + e.what());
    }
    throw InvalidJob("rulebase_json", e.what());
  }
  const control::fuzzy::MembershipCentres& centres = settings.rulebase->centres();
  try {
    settings.start = std::make_shared<const control::fuzzy::Adaptation>(
        a.adaptation_json.empty()
            ? control::fuzzy::Adaptation(centres)
            : control::fuzzy::ParseAdaptationJson(a.adaptation_json, "adaptation_json"));
  } catch (const std::exception& e) {
    throw InvalidJob("adaptation_json", e.what());
  }
  if (!(settings.start->centres() == centres)) {
    throw InvalidJob("adaptation_json", "its membership centres differ from the rulebase's");
  }
  digest.Add(a.adaptation_json);
  const control::ProfileRange range = control::RulebaseRange(*settings.rulebase);
  try {
    settings.profile = control::ParseHopProfile(a.profile_yaml, "profile_yaml", range);
  } catch (const std::exception& e) {
    throw InvalidJob("profile_yaml", e.what());
  }
  digest.Add(a.profile_yaml);
  if (!(a.start_height_m >= range.min_height_m && a.start_height_m <= range.max_height_m)) {
    std::ostringstream m;
    m << a.start_height_m << " is outside the allowed range [" << range.min_height_m << ", "
      << range.max_height_m << "] m (the rulebase's h_o span)";
    throw InvalidJob("start_height_m", m.str());
  }
  settings.start_height_m = a.start_height_m;
  settings.runs = a.runs;
  digest.Add(plant::YamlNumber(a.start_height_m));
  digest.Add(std::to_string(a.runs));
  JobProblem jp;
  jp.fingerprint = digest.Hex();
  jp.problem = std::make_shared<const AdaptationRunProblem>(a.runs);
  jp.evaluations_total = a.runs;
  const auto adapted = std::make_shared<control::fuzzy::Adaptation>(centres);
  jp.run = [settings, adapted](const OptimiseHooks& hooks) {
    return RunAdaptationJob(settings, hooks, adapted.get());
  };
  jp.add_to_result = [adapted](const OptimiseResult&, nlohmann::json& out) {
    // Also of a cancelled job: the adaptation its last recorded run left.
    out["adaptation_json"] = control::fuzzy::AdaptationToJson(*adapted);
    out["adapted_rules"] = adapted->adapted_rules();
  };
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
  digest.Add(IntegratorKey(settings.integrator));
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
                  : spec.kind == "hop"     ? MakeHopProblem(spec, environment)
                  : spec.kind == "train"   ? MakeTrainProblem(spec, environment)
                  : spec.kind == "adapt"   ? MakeAdaptProblem(spec, environment)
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
