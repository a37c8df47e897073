// What a tuner job is asked to do: its kind, the optimiser's settings and budget, and the
// kind's own inputs. Stored with the job as JSON, so that a job resumed after a restart is
// rebuilt from exactly what was submitted.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

struct JobSpec {
  std::string kind = "jump";  // one of JobKinds()
  // extra_objectives among them: an nsga2 job's further objectives, the result's Pareto
  // front's (stored specs from before have none).
  OptimiserSettings optimiser;
  // Where batches (a population's generations, ipopt's differences) are evaluated: "threads"
  // (optimiser.workers threads of the server) or "mpi" (optimiser.workers OpenMPI ranks,
  // tuner/mpi_evaluator.hpp).
  std::string backend = "threads";
  // jump: the baseline jump parameter file's text (empty: configs/jump/table-5-1.yaml);
  // hop: the baseline hopping configuration's, train: the one trained for (empty:
  // configs/control/hopping.yaml).
  std::string params_yaml;
  // jump: the launches each evaluation jumps from ("drop", "ground", "hopping"); empty: drop.
  std::vector<std::string> launches;
  // Plant overrides for the job's own simulated robot, "dotted.key=value", applied after
  // the server's.
  std::vector<std::string> plant_set;
  // calibrate (tuner/calibration.hpp): the logged drop and what to fit to it.
  struct Calibration {
    std::string log_csv;           // the columns of `kurmetctl drop --csv`
    std::vector<std::string> fit;  // dotted plant keys; empty: Sec. 2.5.2's nine
    double torso_height_m = 0.60;  // the drop's pose (Sec. 2.5.2's by default)
    double thigh_deg = -10.0;
    double shank_deg = 10.0;
    int stride = 5;  // every stride-th row of the log is compared
  } calibration;
  // hop (tuner/hop_tuning.hpp): what the sweep measures and which way it is tuned.
  struct Hop {
    std::string objective = "efficiency";  // or "range"
    double reference_height_m = 0.58;
    std::vector<double> thrust_levels_motor_rad;  // ascending; empty: the problem's default
  } hop;
  // adapt (tuner/adaptation_job.hpp): the profile hopped, the rulebase and the adaptation to
  // start from (texts; empty rulebase: the shipped one; empty adaptation: none), the runs.
  // params_yaml is the hopping configuration (empty: the server's).
  struct Adapt {
    std::string profile_yaml;
    std::string rulebase_json;
    std::string adaptation_json;
    int runs = 2;
    double start_height_m = 0.58;
  } adapt;
};

/// A job spec that cannot run: field names the spec field ("max_evaluations",
/// "params_yaml", "log_csv", "fit", "objective", ...), the message says what is allowed (cut short:
/// it may quote what the client sent).
class InvalidJob : public InvalidSetting {
 public:
  using InvalidSetting::InvalidSetting;
  explicit InvalidJob(const InvalidSetting& setting) : InvalidSetting(setting) {}
};

/// The kinds a job may be: "jump", "hop", "calibrate", "train", "adapt". A train or adapt
/// job takes no algorithm (empty) nor budget: it trains every rule once per pass on
/// optimiser.workers threads (its max_evaluations its rules times its passes), or hops its
/// runs one after the other (its max_evaluations its runs).
const std::vector<std::string>& JobKinds();

/// The spec's kind, inputs and optimiser settings (CheckSettings), checked before anything
/// runs; throws InvalidJob.
void CheckJobSpec(const JobSpec& spec);

nlohmann::json JobSpecToJson(const JobSpec& spec);
/// Throws std::runtime_error if the JSON is not a stored spec.
JobSpec JobSpecFromJson(const nlohmann::json& json);

}  // namespace kurmet::tuner
