// kurmetctl's tuner commands over TunerService: `tune jump|calibrate` submits a job (and with
// --wait, or always with --local, watches it to its end and writes the tuned file), `jobs
// list|get|watch|cancel|result|wait|evaluations` look after jobs. A job prints as one JSON
// object with --json: {"name", "done", "error", "metadata": {...}, "result": {...}}; an
// nsga2 job's result has "pareto_front": [{"index", "params": {...}, "objectives": {...}}]
// and "pareto_front_total".
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clients/kurmetctl/commands.hpp"

namespace kurmet::ctl {

/// `tune jump|hop|calibrate|train|adapt`: the job's budget and settings, then each kind's inputs.
struct TuneOptions {
  std::string algorithm;  // the kind's default: cobyla (jump, hop), ipopt (calibrate)
  int max_evaluations = 300;
  double max_seconds = 0;
  std::uint64_t seed = 1;
  int max_stall_evaluations = 0;
  double evaluation_timeout_s = 0;  // 0: none
  int workers = 0;                  // every core of the server
  int population = 0;
  std::string backend = "threads";
  // nsga2's further objectives: metrics by name, a leading '-' maximises one.
  std::vector<std::string> objectives;
  std::vector<std::string> job_plant_set;
  std::string request_id;
  std::string out_path;         // with --wait: the tuned file (jump: only when it is safe)
  std::string pareto_csv_path;  // with --wait: a multi-objective job's Pareto front (CSV)
  bool wait = false;
  // jump: the baseline; empty: the server's configs/jump/table-5-1.yaml. hop: the baseline
  // hopping configuration; empty: the server's configs/control/hopping.yaml.
  std::string params_path;
  // hop: what to tune for (efficiency, range), the reference height and the thrust levels
  // swept (unset, empty: the server's defaults).
  std::string hop_for = "efficiency";
  // adapt: the profile (required), the rulebase and the adaptation to start from (empty:
  // the server's shipped rulebase, no adaptation), the runs, the held start.
  std::string profile_path, rulebase_path, adaptation_path;
  int runs = 2;
  std::optional<double> start_height_m;
  std::optional<double> reference_height_m;
  std::vector<double> thrust_levels_motor_rad;
  std::vector<std::string> launches;  // jump: drop, ground, hopping; empty: drop
  // calibrate: the logged drop (CSV), the plant keys to fit (empty: Sec. 2.5.2's nine), the
  // drop's pose (unset: Sec. 2.5.2's) and the rows compared (0: every 5th).
  std::string log_path;
  std::vector<std::string> fit;
  std::optional<double> torso_height_m, thigh_deg, shank_deg;
  int stride = 0;
};

/// kind: "jump", "hop", "calibrate", "train" or "adapt" (those two take no search options).
void AddTuneOptions(CLI::App& command, TuneOptions& options, const std::string& kind);
int RunTune(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
            const TuneOptions& options, const std::string& kind);

struct JobsOptions {
  std::string action;           // list, get, watch, cancel, result, wait, evaluations
  std::string job;              // operations/tune-N, tune-N or N
  std::string state;            // list: only jobs in this state
  std::string out_path;         // result: write the tuned file here
  std::string pareto_csv_path;  // result: write the Pareto front here (CSV)
};

void AddJobsCommand(CLI::App& app, JobsOptions& options, CLI::App*& command);
int RunJobs(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
            const JobsOptions& options);

}  // namespace kurmet::ctl
