// kurmetctl's tuner commands over TunerService: `tune jump` submits a job (and with --wait,
// or always with --local, watches it to its end and writes the tuned file), `jobs
// list|get|watch|cancel|result|wait|evaluations` look after jobs. A job prints as one JSON
// object with --json: {"name", "done", "error", "metadata": {...}, "result": {...}}.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "clients/kurmetctl/commands.hpp"

namespace kurmet::ctl {

struct TuneJumpOptions {
  std::string algorithm = "cobyla";
  int max_evaluations = 300;
  double max_seconds = 0;
  std::uint64_t seed = 1;
  int max_stall_evaluations = 0;
  int workers = 0;  // every core of the server
  int population = 0;
  std::string backend = "threads";
  std::string params_path;  // the baseline; empty: the server's configs/jump/table-5-1.yaml
  std::vector<std::string> job_plant_set;
  std::string request_id;
  std::string out_path;  // with --wait: the tuned file, written only when it is safe
  bool wait = false;
};

void AddTuneJumpOptions(CLI::App& command, TuneJumpOptions& options);
int RunTuneJump(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
                const TuneJumpOptions& options);

struct JobsOptions {
  std::string action;    // list, get, watch, cancel, result, wait, evaluations
  std::string job;       // operations/tune-N, tune-N or N
  std::string state;     // list: only jobs in this state
  std::string out_path;  // result: write the tuned file here
};

void AddJobsCommand(CLI::App& app, JobsOptions& options, CLI::App*& command);
int RunJobs(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
            const JobsOptions& options);

}  // namespace kurmet::ctl
