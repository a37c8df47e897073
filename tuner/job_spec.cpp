#include "tuner/job_spec.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plant/parameter_range.hpp"

#include "tuner/ipopt_search.hpp"
#include "tuner/population_search.hpp"

namespace kurmet::tuner {
namespace {

constexpr std::size_t kMaxParamsYaml = 1 << 20;
constexpr std::size_t kMaxPlantSet = 64;
constexpr std::size_t kMaxPlantSetEntry = 256;
constexpr std::size_t kMaxLogCsv = 3 << 20;  // within gRPC's 4 MB message
constexpr std::size_t kMaxFit = 64;
constexpr std::size_t kMaxFitKey = 128;
constexpr std::size_t kMaxThrustLevels = 50;
constexpr int kMaxAdaptationRuns = 100;
// Where a hop's height may be asked: a torso above a squat's bottom, below a high jump's TOF.
constexpr plant::Range kReferenceHeightRange_m{0.45, 0.80};
constexpr plant::Range kThrustLevelRange_motor_rad{0.0, 200.0};  // the jump's comm bounds

// "0.9 is not within [0.45, 0.8] m" (a NaN is not within any range).
std::string NotWithin(double v, const plant::Range& r, const char* unit) {
  std::ostringstream s;
  s << v << " is not within [" << r.min << ", " << r.max << "] " << unit;
  return s.str();
}

bool Within(double v, const plant::Range& r) {
  return v >= r.min && v <= r.max;
}

std::string Allowed(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

const std::vector<std::string>& JobKinds() {
  static const std::vector<std::string> kinds = {"jump", "hop", "calibrate", "train", "adapt"};
  return kinds;
}

void CheckJobSpec(const JobSpec& spec) {
  if (std::find(JobKinds().begin(), JobKinds().end(), spec.kind) == JobKinds().end()) {
    throw InvalidJob("kind",
                     "'" + spec.kind.substr(0, 40) + "' is not one of " + Allowed(JobKinds()));
  }
  const OptimiserSettings& o = spec.optimiser;
  if (spec.kind == "train" || spec.kind == "adapt") {
    const std::string job = spec.kind == "train" ? "a training job" : "an adaptation job";
    // Table 3.4's update (or the hopping file's training.accelerated) trains every rule;
    // Eq. 3.7-3.8 adapt them.
    if (!o.algorithm.empty()) {
      throw InvalidJob("algorithm", job +
                                        " takes none (its hopping file's training and "
                                        "adaptation settings say how rules change)");
    }
    if (!o.extra_objectives.empty()) {
      throw InvalidJob("extra_objectives", job + " has no objectives to add");
    }
    // Its budget is its rules or its runs: a limit would stop it half done.
    const char* budget = o.max_seconds != 0                ? "max_seconds"
                         : o.evaluation_timeout_s != 0     ? "evaluation_timeout_s"
                         : !std::isnan(o.target_objective) ? "target_objective"
                         : o.max_stall_evaluations != 0    ? "max_stall_evaluations"
                         : o.population != 0               ? "population"
                                                           : nullptr;
    if (budget) {
      throw InvalidJob(budget, job +
                                   " takes none: it trains every rule once per pass, or "
                                   "hops each of its runs");
    }
    if (spec.backend != "threads") {
      throw InvalidJob("backend", job + " runs on threads of the server");
    }
    OptimiserSettings threads;  // its workers are the training's threads
    threads.workers = o.workers;
    try {
      CheckSettings(threads);
    } catch (const InvalidSetting& e) {
      throw InvalidJob(e);
    }
  } else {
    try {
      CheckSettings(o);
    } catch (const InvalidSetting& e) {
      throw InvalidJob(e);
    }
  }
  if (spec.backend != "threads" && spec.backend != "mpi") {
    throw InvalidJob("backend", "'" + spec.backend.substr(0, 40) + "' is not one of threads, mpi");
  }
  if (spec.backend == "mpi" && !IsPopulationAlgorithm(o.algorithm) &&
      !IsIpoptAlgorithm(o.algorithm)) {
    throw InvalidJob("backend",
                     "mpi evaluates the batches of a population search or of "
                     "ipopt's derivatives; " +
                         o.algorithm + " evaluates one at a time (use threads)");
  }
  if (spec.params_yaml.size() > kMaxParamsYaml) {
    throw InvalidJob("params_yaml", std::to_string(spec.params_yaml.size()) + " bytes; at most " +
                                        std::to_string(kMaxParamsYaml));
  }
  if (spec.plant_set.size() > kMaxPlantSet) {
    throw InvalidJob("plant_set", std::to_string(spec.plant_set.size()) + " entries; at most " +
                                      std::to_string(kMaxPlantSet));
  }
  for (const std::string& entry : spec.plant_set) {
    if (entry.size() > kMaxPlantSetEntry) {
      throw InvalidJob("plant_set", "an entry of " + std::to_string(entry.size()) +
                                        " characters; at most " +
                                        std::to_string(kMaxPlantSetEntry));
    }
  }
  if (spec.launches.size() > 3) {
    throw InvalidJob("launches", std::to_string(spec.launches.size()) +
                                     " launches; at most 3 (drop, ground, hopping)");
  }
  if (spec.kind == "hop") {
    const JobSpec::Hop& h = spec.hop;
    if (h.objective != "efficiency" && h.objective != "range") {
      throw InvalidJob("objective",
                       "'" + h.objective.substr(0, 40) + "' is not one of efficiency, range");
    }
    if (!Within(h.reference_height_m, kReferenceHeightRange_m)) {
      throw InvalidJob("reference_height_m",
                       NotWithin(h.reference_height_m, kReferenceHeightRange_m, "m"));
    }
    const auto& levels = h.thrust_levels_motor_rad;
    if (!levels.empty() && (levels.size() < 2 || levels.size() > kMaxThrustLevels)) {
      throw InvalidJob("thrust_levels_motor_rad",
                       std::to_string(levels.size()) + " levels; allowed 2 to " +
                           std::to_string(kMaxThrustLevels) + " (or none: the default)");
    }
    for (std::size_t i = 0; i < levels.size(); ++i) {
      if (!Within(levels[i], kThrustLevelRange_motor_rad)) {
        throw InvalidJob("thrust_levels_motor_rad",
                         "level " + std::to_string(i + 1) + ": " +
                             NotWithin(levels[i], kThrustLevelRange_motor_rad, "motor rad"));
      }
      if (i > 0 && !(levels[i] > levels[i - 1])) {
        throw InvalidJob("thrust_levels_motor_rad", "the levels must ascend");
      }
    }
    return;
  }
  if (spec.kind == "adapt") {
    const JobSpec::Adapt& a = spec.adapt;
    if (a.profile_yaml.empty()) throw InvalidJob("profile_yaml", "is empty; a profile is needed");
    for (const auto& [field, text] :
         {std::pair{"profile_yaml", &a.profile_yaml}, std::pair{"rulebase_json", &a.rulebase_json},
          std::pair{"adaptation_json", &a.adaptation_json}}) {
      if (text->size() > kMaxParamsYaml) {
        throw InvalidJob(field, std::to_string(text->size()) + " bytes; at most " +
                                    std::to_string(kMaxParamsYaml));
      }
    }
    if (a.runs < 1 || a.runs > kMaxAdaptationRuns) {
      throw InvalidJob("runs", std::to_string(a.runs) + " is not within [1, " +
                                   std::to_string(kMaxAdaptationRuns) + "]");
    }
    // The start height is checked against the rulebase's h_o span when the job's problem is
    // built (the hop sequence's own check).
    return;
  }
  const JobSpec::Calibration& c = spec.calibration;
  if (spec.kind != "calibrate") return;
  if (c.log_csv.empty()) throw InvalidJob("log_csv", "is empty; a calibration needs a logged drop");
  if (c.log_csv.size() > kMaxLogCsv) {
    throw InvalidJob("log_csv", std::to_string(c.log_csv.size()) + " bytes; at most " +
                                    std::to_string(kMaxLogCsv));
  }
  if (c.fit.size() > kMaxFit) {
    throw InvalidJob("fit",
                     std::to_string(c.fit.size()) + " keys; at most " + std::to_string(kMaxFit));
  }
  for (const std::string& key : c.fit) {
    if (key.empty() || key.size() > kMaxFitKey) {
      throw InvalidJob("fit", "a key of " + std::to_string(key.size()) +
                                  " characters; allowed 1 to " + std::to_string(kMaxFitKey));
    }
  }
  // The pose (NaN included) is checked against the plant with its allowed ranges when the
  // job's problem is built (the drop's own check, CalibrationProblem).
}

nlohmann::json JobSpecToJson(const JobSpec& spec) {
  const OptimiserSettings& o = spec.optimiser;
  nlohmann::json j;
  j["kind"] = spec.kind;
  j["backend"] = spec.backend;
  j["algorithm"] = o.algorithm;
  j["max_evaluations"] = o.max_evaluations;
  j["max_seconds"] = o.max_seconds;
  j["target_objective"] =
      std::isnan(o.target_objective) ? nlohmann::json() : nlohmann::json(o.target_objective);
  j["max_stall_evaluations"] = o.max_stall_evaluations;
  j["evaluation_timeout_s"] = o.evaluation_timeout_s;
  j["seed"] = o.seed;
  j["workers"] = o.workers;
  j["population"] = o.population;
  j["initial_step_fraction"] = o.initial_step_fraction;
  j["constraint_tolerance"] = o.constraint_tolerance;
  j["extra_objectives"] = o.extra_objectives;
  j["params_yaml"] = spec.params_yaml;
  j["launches"] = spec.launches;
  j["plant_set"] = spec.plant_set;
  if (spec.kind == "hop") {
    j["hop"] = {{"objective", spec.hop.objective},
                {"reference_height_m", spec.hop.reference_height_m},
                {"thrust_levels_motor_rad", spec.hop.thrust_levels_motor_rad}};
  }
  if (spec.kind == "adapt") {
    const JobSpec::Adapt& a = spec.adapt;
    j["adapt"] = {{"profile_yaml", a.profile_yaml},
                  {"rulebase_json", a.rulebase_json},
                  {"adaptation_json", a.adaptation_json},
                  {"runs", a.runs},
                  {"start_height_m", a.start_height_m}};
  }
  if (spec.kind == "calibrate") {
    const JobSpec::Calibration& c = spec.calibration;
    j["calibration"] = {{"log_csv", c.log_csv},
                        {"fit", c.fit},
                        {"torso_height_m", c.torso_height_m},
                        {"thigh_deg", c.thigh_deg},
                        {"shank_deg", c.shank_deg},
                        {"stride", c.stride}};
  }
  return j;
}

JobSpec JobSpecFromJson(const nlohmann::json& j) {
  try {
    JobSpec spec;
    OptimiserSettings& o = spec.optimiser;
    spec.kind = j.at("kind").get<std::string>();
    spec.backend = j.at("backend").get<std::string>();
    o.algorithm = j.at("algorithm").get<std::string>();
    o.max_evaluations = j.at("max_evaluations").get<int>();
    o.max_seconds = j.at("max_seconds").get<double>();
    if (!j.at("target_objective").is_null()) {
      o.target_objective = j.at("target_objective").get<double>();
    }
    o.max_stall_evaluations = j.at("max_stall_evaluations").get<int>();
    o.evaluation_timeout_s = j.value("evaluation_timeout_s", 0.0);  // none before it existed
    o.seed = j.at("seed").get<std::uint64_t>();
    o.workers = j.at("workers").get<int>();
    o.population = j.at("population").get<int>();
    o.initial_step_fraction = j.at("initial_step_fraction").get<double>();
    o.constraint_tolerance = j.at("constraint_tolerance").get<double>();
    // Specs stored before multi-objective jobs have no extra objectives.
    if (j.contains("extra_objectives")) {
      o.extra_objectives = j.at("extra_objectives").get<std::vector<std::string>>();
    }
    spec.params_yaml = j.at("params_yaml").get<std::string>();
    spec.launches = j.value("launches", std::vector<std::string>{});  // none before them
    spec.plant_set = j.at("plant_set").get<std::vector<std::string>>();
    if (spec.kind == "hop") {
      const nlohmann::json& h = j.at("hop");
      spec.hop.objective = h.at("objective").get<std::string>();
      spec.hop.reference_height_m = h.at("reference_height_m").get<double>();
      spec.hop.thrust_levels_motor_rad = h.at("thrust_levels_motor_rad").get<std::vector<double>>();
    }
    if (spec.kind == "adapt") {
      const nlohmann::json& a = j.at("adapt");
      spec.adapt.profile_yaml = a.at("profile_yaml").get<std::string>();
      spec.adapt.rulebase_json = a.at("rulebase_json").get<std::string>();
      spec.adapt.adaptation_json = a.at("adaptation_json").get<std::string>();
      spec.adapt.runs = a.at("runs").get<int>();
      spec.adapt.start_height_m = a.at("start_height_m").get<double>();
    }
    if (spec.kind == "calibrate") {
      const nlohmann::json& c = j.at("calibration");
      JobSpec::Calibration& out = spec.calibration;
      out.log_csv = c.at("log_csv").get<std::string>();
      out.fit = c.at("fit").get<std::vector<std::string>>();
      out.torso_height_m = c.at("torso_height_m").get<double>();
      out.thigh_deg = c.at("thigh_deg").get<double>();
      out.shank_deg = c.at("shank_deg").get<double>();
      out.stride = c.at("stride").get<int>();
    }
    return spec;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not a stored job spec: ") + e.what());
  }
}

}  // namespace kurmet::tuner
