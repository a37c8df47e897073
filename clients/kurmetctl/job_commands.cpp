#include "clients/kurmetctl/job_commands.hpp"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>
#include <grpcpp/client_context.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "clients/common/plant_options.hpp"
#include "clients/common/sequence_output.hpp"
#include "clients/kurmetctl/client_errors.hpp"
#include "control/fuzzy/adaptation.hpp"
#include "control/fuzzy/atomic_file.hpp"
#include "kurmet/v1/tuner_service.grpc.pb.h"
#include "tuner/optimiser.hpp"

namespace kurmet::ctl {
namespace {

using clients::JsonNumber;
using clients::kExitError;
using clients::kExitOk;
using clients::kExitUsage;

constexpr double kWaitSliceS = 60;             // one WaitJob call; `jobs wait` repeats it
constexpr int kNameWidth = 46;                 // of the report's name column
constexpr std::size_t kMaxLogBytes = 3 << 20;  // a calibration's log_csv, as the server allows
constexpr int kParetoRows = 20;                // of the report's Pareto front

std::string JobName(const std::string& id) {
  if (!id.empty() && id.find_first_not_of("0123456789") == std::string::npos) {
    return "operations/tune-" + id;
  }
  if (id.rfind("tune-", 0) == 0) return "operations/" + id;
  return id;
}

std::string JobStateName(v1::JobState s) {
  return EnumValueName(v1::JobState_Name(s), "JOB_STATE_");
}

nlohmann::json Values(const google::protobuf::RepeatedPtrField<v1::NamedValue>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& v : values) j[v.name()] = JsonNumber(v.value());
  return j;
}

double ValueOf(const google::protobuf::RepeatedPtrField<v1::NamedValue>& values,
               const std::string& name) {
  for (const auto& v : values) {
    if (v.name() == name) return v.value();
  }
  return std::nan("");
}

std::string Time(const google::protobuf::Timestamp& t) {
  return google::protobuf::util::TimeUtil::ToString(t);
}

struct Job {
  google::longrunning::Operation operation;
  v1::TuningMetadata metadata;
  bool has_result = false;
  v1::TuningResult result;

  explicit Job(google::longrunning::Operation op) : operation(std::move(op)) {
    operation.metadata().UnpackTo(&metadata);
    has_result = operation.has_response() && operation.response().UnpackTo(&result);
  }

  nlohmann::json ToJson() const {
    nlohmann::json j;
    j["name"] = operation.name();
    j["done"] = operation.done();
    j["error"] = nlohmann::json();
    if (operation.has_error()) {
      const RpcError e = DescribeStatus(
          grpc::Status(static_cast<grpc::StatusCode>(operation.error().code()),
                       operation.error().message(), operation.error().SerializeAsString()));
      j["error"] = {{"code", e.code}, {"reason", e.reason}, {"message", e.message}};
    }
    const v1::TuningMetadata& m = metadata;
    nlohmann::json md;
    md["kind"] = m.kind();
    md["state"] = JobStateName(m.state());
    md["request_id"] = m.request_id();
    md["evaluations_done"] = m.evaluations_done();
    md["max_evaluations"] = m.max_evaluations();
    md["evaluations_replayed"] = m.evaluations_replayed();
    md["resumes"] = m.resumes();
    md["best_objective"] = m.has_best() ? JsonNumber(m.best_objective()) : nlohmann::json();
    md["best_constraints_ok"] = m.has_best() && m.best_constraints_ok();
    md["best_metrics"] = Values(m.best_metrics());
    md["evaluation_seconds"] = m.evaluation_seconds();
    md["eta_s"] = m.eta_s();
    md["create_time"] = Time(m.create_time());
    md["start_time"] = m.has_start_time() ? nlohmann::json(Time(m.start_time())) : nlohmann::json();
    md["end_time"] = m.has_end_time() ? nlohmann::json(Time(m.end_time())) : nlohmann::json();
    std::string spec;
    google::protobuf::util::JsonPrintOptions print;
    print.preserve_proto_field_names = true;
    (void)google::protobuf::util::MessageToJsonString(m.spec(), &spec, print);
    md["spec"] = nlohmann::json::parse(spec);
    j["metadata"] = md;
    j["result"] = nlohmann::json();
    if (has_result) {
      const v1::TuningResult& r = result;
      nlohmann::json rj;
      rj["evaluations"] = r.evaluations();
      rj["stop_reason"] = r.stop_reason();
      rj["constraints_ok"] = r.constraints_ok();
      rj["best_index"] = r.best_index();
      rj["best_objective"] = JsonNumber(r.best_objective());
      rj["best_params"] = Values(r.best_params());
      rj["constraints"] = Values(r.constraints());
      rj["metrics"] = Values(r.metrics());
      if (metadata.kind() == "adapt") {
        rj["adaptation_json"] = r.adaptation_json();
        rj["adapted_rules"] = r.adapted_rules();
      } else if (metadata.kind() == "train") {
        rj["rules"] = r.rules();
        rj["rules_converged"] = r.rules_converged();
        rj["unconverged_rules"] =
            std::vector<std::string>(r.unconverged_rules().begin(), r.unconverged_rules().end());
        rj["test_hops"] = r.test_hops();
        rj["rulebase_json"] = r.rulebase_json();
      } else if (metadata.kind() == "hop") {
        rj["thrust_at_reference_motor_rad"] = JsonNumber(r.thrust_at_reference_motor_rad());
        rj["baseline_thrust_at_reference_motor_rad"] =
            JsonNumber(r.baseline_thrust_at_reference_motor_rad());
        rj["stable_height_span_m"] = JsonNumber(r.stable_height_span_m());
        rj["baseline_stable_height_span_m"] = JsonNumber(r.baseline_stable_height_span_m());
      } else {
        rj["primary_height_m"] = JsonNumber(r.primary_height_m());
        rj["baseline_primary_height_m"] = JsonNumber(r.baseline_primary_height_m());
      }
      rj["baseline_constraints_ok"] = r.baseline_constraints_ok();
      rj["params_yaml"] = r.params_yaml();
      if (r.fitted_size() > 0) {
        nlohmann::json fitted = nlohmann::json::object();
        for (const v1::FittedParameter& f : r.fitted()) {
          fitted[f.key()] = {{"value", JsonNumber(f.value())},
                             {"start", JsonNumber(f.start())},
                             {"ci95", {JsonNumber(f.ci95_low()), JsonNumber(f.ci95_high())}},
                             {"identifiable", f.identifiable()},
                             {"why", f.why()}};
        }
        rj["fitted"] = fitted;
        rj["residual_rms"] = JsonNumber(r.residual_rms());
        rj["simulation_noise_rms"] = JsonNumber(r.simulation_noise_rms());
        rj["plant_yaml"] = r.plant_yaml();
      }
      if (r.pareto_front_size() > 0) {
        nlohmann::json front = nlohmann::json::array();
        for (const v1::ParetoPoint& p : r.pareto_front()) {
          front.push_back({{"index", p.index()},
                           {"params", Values(p.params())},
                           {"objectives", Values(p.objectives())}});
        }
        rj["pareto_front"] = front;
        rj["pareto_front_total"] = r.pareto_front_total();
      }
      j["result"] = rj;
    }
    return j;
  }

  /// A calibration's table: each value, its start and interval, and why it is not
  /// identifiable where it is not.
  void PrintFitted(std::ostream& out) const {
    const v1::TuningResult& r = result;
    out << std::left << std::setw(kNameWidth) << "residual rms (sensor resolutions)" << std::right
        << std::setw(10) << r.residual_rms() << "   (the simulation's own noise "
        << r.simulation_noise_rms() << ")\n\n";
    out << std::left << std::setw(kNameWidth) << "parameter" << std::right << std::setw(12)
        << "fitted" << std::setw(12) << "start"
        << "   95 % interval\n"
        << std::defaultfloat << std::setprecision(5);
    for (const v1::FittedParameter& f : r.fitted()) {
      out << std::left << std::setw(kNameWidth) << f.key() << std::right << std::setw(12)
          << f.value() << std::setw(12) << f.start() << "   [" << f.ci95_low() << ", "
          << f.ci95_high() << "]" << (f.identifiable() ? "" : "  not identifiable: " + f.why())
          << "\n";
    }
  }

  /// A multi-objective job's front: its objectives for at most kParetoRows points spread
  /// evenly over it (in ascending objective, the first and the last among them).
  void PrintParetoFront(std::ostream& out) const {
    const v1::TuningResult& r = result;
    const int n = r.pareto_front_size();
    out << "\nPareto front: " << r.pareto_front_total()
        << " safe evaluations, none dominated by another"
        << (r.pareto_front_total() > n
                ? " (the result keeps the " + std::to_string(n) + " of least objective)"
                : "")
        << "\n";
    // A column per objective, as wide as its name.
    std::vector<int> widths;
    out << std::right << std::setw(8) << "index";
    for (const auto& v : r.pareto_front(0).objectives()) {
      widths.push_back(std::max(12, static_cast<int>(v.name().size()) + 2));
      out << std::setw(widths.back()) << v.name();
    }
    out << "\n";
    const int rows = std::min(n, kParetoRows);
    for (int k = 0; k < rows; ++k) {
      const int i = rows == 1 ? 0 : static_cast<int>(std::lround(k * (n - 1.0) / (rows - 1)));
      const v1::ParetoPoint& p = r.pareto_front(i);
      out << std::setw(8) << p.index();
      for (int c = 0; c < p.objectives_size() && c < std::ssize(widths); ++c) {
        out << std::setw(widths[static_cast<std::size_t>(c)]) << p.objectives(c).value();
      }
      out << "\n";
    }
    if (n > rows) {
      out << "(" << n - rows
          << " more between these; `kurmetctl jobs result ID --pareto-csv FILE` writes them "
             "all)\n";
    }
  }

  /// One line: name, state, evaluations, best.
  std::string Summary() const {
    std::ostringstream s;
    s << operation.name() << "  " << JobStateName(metadata.state()) << "  "
      << metadata.evaluations_done() << "/" << metadata.max_evaluations() << " evaluations";
    const double primary = ValueOf(metadata.best_metrics(), "primary_height_m");
    const double residual = ValueOf(metadata.best_metrics(), "residual_rms");
    const double span = ValueOf(metadata.best_metrics(), "stable_height_span_m");
    const double thrust = ValueOf(metadata.best_metrics(), "thrust_at_reference_motor_rad");
    if (metadata.kind() == "train") {
      s << " (rules trained)";
    } else if (metadata.kind() == "adapt") {
      s << " (adapted runs)";
    } else if (metadata.has_best() && metadata.kind() == "hop") {
      s << "  best " << std::fixed << std::setprecision(3) << "thrust " << thrust
        << " motor rad, stable span " << span << " m"
        << (metadata.best_constraints_ok() ? " (safe)" : " (unsafe)");
    } else if (metadata.has_best() && std::isfinite(primary)) {
      s << "  best primary " << std::fixed << std::setprecision(3) << primary << " m"
        << (metadata.best_constraints_ok() ? " (safe)" : " (unsafe)");
    } else if (metadata.has_best() && std::isfinite(residual)) {
      s << "  best residual rms " << std::fixed << std::setprecision(3) << residual;
    }
    if (operation.has_error()) s << "  " << operation.error().message();
    return s.str();
  }

  void PrintReport(std::ostream& out) const {
    out << Summary() << "\n";
    if (!has_result) return;
    const v1::TuningResult& r = result;
    out << "stopped: " << r.stop_reason() << "; best is evaluation " << r.best_index() << "\n\n"
        << std::fixed << std::setprecision(4);
    if (r.fitted_size() > 0) {
      PrintFitted(out);
      return;
    }
    if (metadata.kind() == "adapt") {
      out << "the last run (" << r.adapted_rules() << " rules adapted so far):\n";
      for (const auto& v : r.metrics()) {
        if (v.name().rfind("offset.", 0) == 0) continue;  // the adaptation itself
        out << std::left << std::setw(kNameWidth) << v.name() << std::right << std::setw(10)
            << v.value() << "\n";
      }
      out << "(each run's: `kurmetctl jobs evaluations " << operation.name() << "`)\n";
      out.unsetf(std::ios::floatfield);
      return;
    }
    if (metadata.kind() == "train") {
      out << r.rules_converged() << " of " << r.rules() << " rules converged, " << r.test_hops()
          << " test hops";
      if (r.unconverged_rules_size() > 0) {
        out << "; not converged (each keeps its best test hop's outputs):";
        for (const std::string& rule : r.unconverged_rules()) out << " " << rule;
      }
      out << "\n";
      out.unsetf(std::ios::floatfield);
      return;
    }
    const bool hop = metadata.kind() == "hop";
    const auto baseline = [&](const char* name, double best, double base) {
      out << std::left << std::setw(kNameWidth) << name << std::right << std::setw(10) << best
          << "   (baseline " << base << (r.baseline_constraints_ok() ? ", safe)" : ", unsafe)")
          << "\n";
    };
    if (hop) {
      baseline("thrust_at_reference_motor_rad", r.thrust_at_reference_motor_rad(),
               r.baseline_thrust_at_reference_motor_rad());
      baseline("stable_height_span_m", r.stable_height_span_m(), r.baseline_stable_height_span_m());
    } else {
      baseline("primary_height_m", r.primary_height_m(), r.baseline_primary_height_m());
    }
    for (const auto& v : r.metrics()) {
      if (v.name() == "primary_height_m" || v.name() == "thrust_at_reference_motor_rad" ||
          v.name() == "stable_height_span_m") {
        continue;
      }
      out << std::left << std::setw(kNameWidth) << v.name() << std::right << std::setw(10)
          << v.value() << "\n";
    }
    for (const auto& v : r.constraints()) {
      out << std::left << std::setw(kNameWidth) << ("constraint " + v.name() + " (<= 0)")
          << std::right << std::setw(10) << v.value() << "\n";
    }
    out << "\n";
    for (const auto& v : r.best_params()) {
      out << std::left << std::setw(kNameWidth) << v.name() << std::right << std::setw(10)
          << v.value() << "\n";
    }
    if (r.pareto_front_size() > 0) PrintParetoFront(out);
    out.unsetf(std::ios::floatfield);
  }
};

void PrintJob(const GlobalOptions& g, const Job& job, bool report) {
  if (g.json) {
    std::cout << job.ToJson().dump(2) << "\n";
  } else if (report) {
    job.PrintReport(std::cout);
  } else {
    std::cout << job.Summary() << "\n";
  }
}

// Progress on stderr: a bar redrawn in place on a terminal, else a line per tenth of the
// budget and per change of state.
class ProgressBar {
 public:
  ProgressBar() : terminal_(isatty(STDERR_FILENO) != 0) {}
  void Show(const Job& job) {
    const v1::TuningMetadata& m = job.metadata;
    const int tenth = m.max_evaluations() > 0 ? 10 * m.evaluations_done() / m.max_evaluations() : 0;
    if (!terminal_ && tenth == last_tenth_ && m.state() == last_state_) return;
    last_tenth_ = tenth;
    last_state_ = m.state();
    constexpr int kWidth = 24;
    const int filled =
        m.max_evaluations() > 0
            ? kWidth * std::min(m.evaluations_done(), m.max_evaluations()) / m.max_evaluations()
            : 0;
    std::cerr << (terminal_ ? "\r" : "") << "["
              << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] "
              << job.Summary().substr(job.operation.name().size() + 2);
    if (m.eta_s() > 0) std::cerr << "  ETA " << static_cast<long>(std::ceil(m.eta_s())) << " s";
    std::cerr << (terminal_ ? "\033[K" : "\n") << std::flush;
  }
  void End() {
    if (terminal_) std::cerr << "\n";
  }

 private:
  bool terminal_;
  int last_tenth_ = -1;
  v1::JobState last_state_ = v1::JOB_STATE_UNSPECIFIED;
};

// Streams the job until it is done; progress on stderr, or one JSON line per update on
// stdout with json_lines. The last operation seen, or the failed status.
grpc::Status Watch(v1::TunerService::Stub& stub, const std::string& name, bool json_lines,
                   std::optional<Job>& last) {
  grpc::ClientContext context;
  Interrupt::Register(&context);
  v1::WatchJobRequest request;
  request.set_name(name);
  auto reader = stub.WatchJob(&context, request);
  google::longrunning::Operation op;
  ProgressBar bar;
  while (reader->Read(&op)) {
    last.emplace(op);
    if (json_lines) {
      std::cout << last->ToJson().dump() << std::endl;
    } else {
      bar.Show(*last);
    }
  }
  if (!json_lines) bar.End();
  const grpc::Status status = reader->Finish();
  Interrupt::Unregister();
  return status;
}

// The job's file: a jump or hop job's best safe parameters, a calibration's fitted plant, a
// training's rulebase, an adaptation job's adaptation (its previous file kept as FILE.bak, as
// `hop --adaptation` keeps it).
int WriteTunedFile(const Job& job, const std::string& path, const std::string& command) {
  if (path.empty()) return kExitOk;
  const v1::TuningResult& r = job.result;
  const std::string& kind = job.metadata.kind();
  const auto refuse = [&](const std::string& why) {
    std::cerr << "kurmetctl " << command << ": " << why << ": nothing written to " << path << "\n";
    return kExitError;
  };
  std::function<void()> write;
  if (kind == "train" || kind == "adapt") {
    const std::string& text = kind == "train" ? r.rulebase_json() : r.adaptation_json();
    if (!job.has_result || text.empty()) return refuse("the " + kind + " job did not complete");
    if (kind == "train") {
      write = [&] { control::fuzzy::WriteFileAtomically(path, text); };
    } else {
      write = [&] {
        control::fuzzy::WriteAdaptationFile(
            path, control::fuzzy::ParseAdaptationJson(text, "adaptation_json"));
      };
    }
  } else {
    // A calibration's fitted plant stands whatever its constraints; a tuning's file only
    // when its best satisfies every one.
    const std::string& text = kind == "calibrate" ? r.plant_yaml() : r.params_yaml();
    if (!job.has_result || text.empty() || (kind != "calibrate" && !r.constraints_ok())) {
      return refuse("no evaluation satisfied every constraint");
    }
    write = [&] { control::fuzzy::WriteFileAtomically(path, text); };
  }
  try {
    write();
  } catch (const std::exception& e) {
    std::cerr << "kurmetctl " << command << ": " << e.what() << "\n";
    return kExitError;
  }
  std::cerr << "wrote " << path << "\n";
  return kExitOk;
}

// A multi-objective job's Pareto front as CSV: index, the objectives, the parameters.
int WriteParetoCsv(const Job& job, const std::string& path, const std::string& command) {
  if (path.empty()) return kExitOk;
  if (!job.has_result || job.result.pareto_front_size() == 0) {
    std::cerr << "kurmetctl " << command
              << ": the job has no Pareto front (only an nsga2 job with safe evaluations has "
                 "one): nothing written to "
              << path << "\n";
    return kExitError;
  }
  const v1::TuningResult& r = job.result;
  std::ostringstream csv;
  csv << std::setprecision(17) << "index";
  for (const auto& v : r.pareto_front(0).objectives()) csv << "," << v.name();
  for (const auto& v : r.pareto_front(0).params()) csv << "," << v.name();
  csv << "\n";
  for (const v1::ParetoPoint& p : r.pareto_front()) {
    csv << p.index();
    for (const auto& v : p.objectives()) csv << "," << v.value();
    for (const auto& v : p.params()) csv << "," << v.value();
    csv << "\n";
  }
  try {
    control::fuzzy::WriteFileAtomically(path, csv.str());
  } catch (const std::exception& e) {
    std::cerr << "kurmetctl " << command << ": " << e.what() << "\n";
    return kExitError;
  }
  std::cerr << "wrote " << path << " (" << r.pareto_front_size() << " points)\n";
  return kExitOk;
}

// The search's options: its algorithm, budgets, seed, parallelism and objectives.
void AddSearchOptions(CLI::App& command, TuneOptions& o, const std::string& kind) {
  command
      .add_option("--algorithm", o.algorithm,
                  "NLopt (cobyla, bobyqa, neldermead, isres, esch, crs2, direct), pagmo2 "
                  "(gaco, pso_gen, sga, de, cmaes; nsga2, multi-objective: --objective) or "
                  "ipopt")
      ->capture_default_str()
      ->check(CLI::IsMember(tuner::Algorithms()));
  command.add_option("--max-evals", o.max_evaluations, "Evaluations at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  command
      .add_option("--max-seconds", o.max_seconds,
                  "Time spent evaluating at most, over restarts (s; 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  command
      .add_option("--max-stall", o.max_stall_evaluations,
                  "Stop after this many evaluations without improvement (0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command
      .add_option("--eval-timeout", o.evaluation_timeout_s,
                  "An evaluation running longer than this is stopped and recorded as failed (s; "
                  "0: no limit)")
      ->check(CLI::Range(0.0, 604800.0));
  command.add_option("--seed", o.seed, "Seed of the job (global algorithms)")
      ->capture_default_str();
  command
      .add_option("--workers", o.workers,
                  "Threads evaluating a batch: a population's generation, ipopt's differences "
                  "(0: every core of the server)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  command.add_option("--population", o.population, "A population search's size (0: 24)")
      ->check(CLI::Range(0, 10000));
  command
      .add_option("--backend", o.backend,
                  "Where batches are evaluated: threads of the server, or --workers OpenMPI "
                  "ranks (kurmetd --mpi-launcher)")
      ->capture_default_str()
      ->check(CLI::IsMember({"threads", "mpi"}));
  command
      .add_option("--objective", o.objectives,
                  std::string("nsga2's further objective besides the job's own (at least one): "
                              "a metric by name, minimised, or '-' and its name, maximised ") +
                      (kind == "jump"  ? "(primary_height_m, peak_current_a, "
                                         "smallest_joint_margin_rad, recovery_tof_height_m; e.g. "
                                         "--objective peak_current_a --objective "
                                         "-smallest_joint_margin_rad)"
                       : kind == "hop" ? "(thrust_at_reference_motor_rad, stable_height_span_m, "
                                         "velocity_sd_m_s, peak_current_a, ...; e.g. --for "
                                         "efficiency --objective -stable_height_span_m)"
                                       : "(residual_rms)") +
                      "; repeat --objective for each (a '-' value right after it is its "
                      "value), or give a comma list")
      ->delimiter(',')
      ->type_name("[-]METRIC");
}

}  // namespace

void AddTuneOptions(CLI::App& command, TuneOptions& o, const std::string& kind) {
  if (kind == "train") {
    command
        .add_option("--workers", o.workers,
                    "Threads training rules side by side (0: every core of the server)")
        ->capture_default_str()
        ->check(CLI::Range(0, 256));
    command
        .add_option("--params", o.params_path,
                    "The hopping configuration to train for (a `tune hop` result; default: the "
                    "server's configs/control/hopping.yaml)")
        ->type_name("FILE");
  } else if (kind == "adapt") {
    command.add_option("--profile", o.profile_path, "The hop profile (YAML, as `hop --profile`)")
        ->type_name("FILE")
        ->required();
    command
        .add_option("--rulebase", o.rulebase_path,
                    "The trained rulebase (default: the server's configs/rulebase/nominal.json)")
        ->type_name("FILE");
    command
        .add_option("--adaptation", o.adaptation_path,
                    "The adaptation to start from (default: none)")
        ->type_name("FILE");
    command.add_option("--runs", o.runs, "Adapted runs of the profile, one after the other")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    command.add_option("--start-height", o.start_height_m,
                       "Torso height of each run's held start (m; default 0.58)");
    command
        .add_option("--hopping", o.params_path,
                    "Hopping configuration (default: the server's configs/control/hopping.yaml)")
        ->type_name("FILE");
  } else {
    AddSearchOptions(command, o, kind);
  }
  if (kind == "jump") {
    command
        .add_option("--params", o.params_path,
                    "Baseline jump parameters (default: the server's "
                    "configs/jump/table-5-1.yaml)")
        ->type_name("FILE");
    command
        .add_option("--launch", o.launches,
                    "Launches each evaluation jumps from, the lowest primary counting: drop "
                    "(default), ground (adds the crouch's values), hopping")
        ->delimiter(',')
        ->check(CLI::IsMember({"drop", "ground", "hopping"}))
        ->type_name("LAUNCH,...");
  } else if (kind == "hop") {
    command
        .add_option("--params", o.params_path,
                    "Baseline hopping configuration (default: the server's "
                    "configs/control/hopping.yaml)")
        ->type_name("FILE");
    command
        .add_option("--for", o.hop_for,
                    "efficiency: the least common thrust that holds the reference height; "
                    "range: the widest span of stable heights")
        ->capture_default_str()
        ->check(CLI::IsMember({"efficiency", "range"}));
    command.add_option("--reference-height", o.reference_height_m,
                       "The hop height the stable span must hold (m; default 0.58)");
    command
        .add_option("--thrust-levels", o.thrust_levels_motor_rad,
                    "Common thrust levels swept, ascending (motor rad; default 10,20,...,90)")
        ->delimiter(',')
        ->type_name("RAD,RAD,...");
  } else if (kind == "calibrate") {
    command
        .add_option("--log", o.log_path,
                    "The logged drop: CSV with the columns of `kurmetctl drop --csv` (the "
                    "sensor columns suffice)")
        ->type_name("FILE.csv")
        ->required();
    command
        .add_option("--fit", o.fit,
                    "Plant keys to fit, dotted as --plant-set names them (default: Sec. "
                    "2.5.2's nine)")
        ->delimiter(',')
        ->type_name("KEY,KEY,...");
    command.add_option("--height", o.torso_height_m,
                       "Torso height the log's drop was released from (m; default 0.60)");
    command.add_option("--thigh-deg", o.thigh_deg, "Its thigh link angle (deg; default -10)");
    command.add_option("--shank-deg", o.shank_deg, "Its shank link angle (deg; default 10)");
    command.add_option("--stride", o.stride, "Compare every N-th row of the log (0: 5)")
        ->check(CLI::Range(0, 1000));
  }
  command.add_option("--job-plant-set", o.job_plant_set,
                     "Plant override for the job's own robot, dotted.key=value (repeatable)");
  command.add_option("--request-id", o.request_id,
                     "Makes a retried submit the same job (at most 128 characters)");
  command.add_flag("--wait", o.wait, "Watch the job to its end (always, with --local)");
  command
      .add_option("--out", o.out_path,
                  kind == "jump"    ? "With --wait: write the best safe jump parameters here (YAML)"
                  : kind == "hop"   ? "With --wait: write the best safe hopping configuration here "
                                      "(YAML; train a rulebase for it before hopping on it)"
                  : kind == "train" ? "With --wait: write the trained rulebase here (JSON)"
                  : kind == "adapt" ? "With --wait: write the adaptation the last run left here "
                                      "(JSON; `hop --adaptation` reads it)"
                                    : "With --wait: write the fitted plant here (YAML)")
      ->type_name("FILE");
  if (kind == "train" || kind == "adapt") return;
  command
      .add_option("--pareto-csv", o.pareto_csv_path,
                  "With --wait, nsga2: write the Pareto front here (CSV: index, the "
                  "objectives, the parameters)")
      ->type_name("FILE.csv");
}

int RunTune(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
            const TuneOptions& o, const std::string& kind) {
  const std::string command = "tune " + kind;
  v1::SubmitJobRequest request;
  request.set_request_id(o.request_id);
  v1::JobSpec& spec = *request.mutable_spec();
  try {
    if (kind == "jump") {
      v1::JumpTuningSpec& jump = *spec.mutable_jump();
      if (!o.params_path.empty())
        jump.set_params_yaml(control::fuzzy::ReadWholeFile(o.params_path));
      for (const std::string& s : o.job_plant_set) jump.add_plant_set(s);
      for (const std::string& l : o.launches) jump.add_launches(l);
    } else if (kind == "hop") {
      v1::HopTuningSpec& hop = *spec.mutable_hop();
      if (!o.params_path.empty()) hop.set_params_yaml(control::fuzzy::ReadWholeFile(o.params_path));
      for (const std::string& s : o.job_plant_set) hop.add_plant_set(s);
      hop.set_objective(o.hop_for);
      if (o.reference_height_m) hop.set_reference_height_m(*o.reference_height_m);
      for (double v : o.thrust_levels_motor_rad) hop.add_thrust_levels_motor_rad(v);
    } else if (kind == "train") {
      v1::TrainingSpec& train = *spec.mutable_train();
      if (!o.params_path.empty()) {
        train.set_params_yaml(control::fuzzy::ReadWholeFile(o.params_path));
      }
      for (const std::string& s : o.job_plant_set) train.add_plant_set(s);
    } else if (kind == "adapt") {
      v1::AdaptationSpec& adapt = *spec.mutable_adapt();
      adapt.set_profile_yaml(control::fuzzy::ReadWholeFile(o.profile_path));
      if (!o.rulebase_path.empty()) {
        adapt.set_rulebase_json(control::fuzzy::ReadWholeFile(o.rulebase_path));
      }
      if (!o.adaptation_path.empty()) {
        adapt.set_adaptation_json(control::fuzzy::ReadWholeFile(o.adaptation_path));
      }
      if (!o.params_path.empty())
        adapt.set_hopping_yaml(control::fuzzy::ReadWholeFile(o.params_path));
      adapt.set_runs(o.runs);
      if (o.start_height_m) adapt.set_start_height_m(*o.start_height_m);
      for (const std::string& s : o.job_plant_set) adapt.add_plant_set(s);
    } else {
      v1::CalibrationSpec& c = *spec.mutable_calibrate();
      c.set_log_csv(control::fuzzy::ReadWholeFile(o.log_path));
      if (c.log_csv().size() > kMaxLogBytes) {
        std::cerr << "kurmetctl " << command << ": --log: " << o.log_path << " has "
                  << c.log_csv().size() << " bytes; at most " << kMaxLogBytes
                  << " (keep the sensor columns, or a shorter log)\n";
        return kExitUsage;
      }
      for (const std::string& key : o.fit) c.add_fit(key);
      if (o.torso_height_m) c.set_torso_height_m(*o.torso_height_m);
      if (o.thigh_deg) c.set_thigh_deg(*o.thigh_deg);
      if (o.shank_deg) c.set_shank_deg(*o.shank_deg);
      c.set_stride(o.stride);
      for (const std::string& s : o.job_plant_set) c.add_plant_set(s);
    }
  } catch (const std::exception& e) {
    std::cerr << "kurmetctl " << command << ": "
              << (kind == "calibrate" ? "--log: "
                  : kind == "adapt"   ? ""
                                      : "--params: ")
              << e.what() << "\n";
    return kExitUsage;
  }
  spec.set_workers(o.workers);
  if (kind != "train" && kind != "adapt") {
    spec.set_algorithm(o.algorithm);
    spec.set_max_evaluations(o.max_evaluations);
    spec.set_max_seconds(o.max_seconds);
    spec.set_seed(o.seed);
    spec.set_max_stall_evaluations(o.max_stall_evaluations);
    spec.set_evaluation_timeout_s(o.evaluation_timeout_s);
    spec.set_population(o.population);
    spec.set_backend(o.backend);
  }
  for (const std::string& objective : o.objectives) spec.add_extra_objectives(objective);
  auto stub = v1::TunerService::NewStub(channel);
  google::longrunning::Operation submitted;
  {
    grpc::ClientContext context;
    SetDeadline(context, g.timeout_s);
    const grpc::Status rpc = stub->SubmitJob(&context, request, &submitted);
    if (!rpc.ok()) return ReportError(command.c_str(), g, rpc);
  }
  if (!o.wait && !g.local) {
    PrintJob(g, Job(submitted), false);
    return kExitOk;
  }
  std::optional<Job> last;
  const grpc::Status watched = Watch(*stub, submitted.name(), false, last);
  if (!watched.ok()) return ReportError(command.c_str(), g, watched);
  if (!last || !last->operation.done()) {
    std::cerr << "kurmetctl " << command << ": the watch ended before the job did\n";
    return kExitError;
  }
  PrintJob(g, *last, true);
  if (last->metadata.state() != v1::JOB_STATE_SUCCEEDED) return kExitError;
  const int front = WriteParetoCsv(*last, o.pareto_csv_path, command);
  if (!o.out_path.empty()) return std::max(front, WriteTunedFile(*last, o.out_path, command));
  return front != kExitOk || !last->result.constraints_ok() ? kExitError : kExitOk;
}

void AddJobsCommand(CLI::App& app, JobsOptions& o, CLI::App*& command) {
  command = app.add_subcommand(
      "jobs",
      "The tuner's jobs: list, get ID, watch ID, cancel ID, result ID [--out FILE] "
      "[--pareto-csv FILE], wait ID, evaluations ID (CSV)");
  command->add_option("action", o.action, "list, get, watch, cancel, result, wait, evaluations")
      ->required()
      ->check(CLI::IsMember({"list", "get", "watch", "cancel", "result", "wait", "evaluations"}));
  command->add_option("id", o.job, "The job: operations/tune-N, tune-N or N");
  command->add_option("--state", o.state, "list: only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "failed", "cancelled"}));
  command->add_option("--out", o.out_path, "result: write the tuned parameter file here")
      ->type_name("FILE");
  command
      ->add_option("--pareto-csv", o.pareto_csv_path,
                   "result: write an nsga2 job's Pareto front here (CSV: index, the objectives, "
                   "the parameters)")
      ->type_name("FILE.csv");
}

int RunJobs(const std::shared_ptr<grpc::Channel>& channel, const GlobalOptions& g,
            const JobsOptions& o) {
  auto stub = v1::TunerService::NewStub(channel);
  const std::string command = "jobs " + o.action;
  if (o.action == "list") {
    v1::ListJobsRequest request;
    if (!o.state.empty()) {
      std::string upper = "JOB_STATE_" + o.state;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
      v1::JobState_Parse(upper, &state);
      request.set_state(state);
    }
    v1::ListJobsResponse response;
    grpc::ClientContext context;
    SetDeadline(context, g.timeout_s);
    const grpc::Status rpc = stub->ListJobs(&context, request, &response);
    if (!rpc.ok()) return ReportError(command.c_str(), g, rpc);
    nlohmann::json all = nlohmann::json::array();
    for (const auto& op : response.jobs()) {
      if (g.json) {
        all.push_back(Job(op).ToJson());
      } else {
        std::cout << Job(op).Summary() << "\n";
      }
    }
    if (g.json) std::cout << all.dump(2) << "\n";
    return kExitOk;
  }
  if (o.job.empty()) {
    std::cerr << "kurmetctl " << command << ": which job? (operations/tune-N, tune-N or N)\n";
    return kExitUsage;
  }
  const std::string name = JobName(o.job);
  if (o.action == "watch") {
    std::optional<Job> last;
    const grpc::Status rpc = Watch(*stub, name, g.json, last);
    if (!rpc.ok()) return ReportError(command.c_str(), g, rpc);
    if (last && !g.json) last->PrintReport(std::cout);
    return kExitOk;
  }
  if (o.action == "evaluations") {
    // A page at a time; the header from the first.
    v1::ListEvaluationsRequest request;
    request.set_name(name);
    bool header = true;
    do {
      v1::ListEvaluationsResponse response;
      grpc::ClientContext context;
      SetDeadline(context, g.timeout_s);
      const grpc::Status rpc = stub->ListEvaluations(&context, request, &response);
      if (!rpc.ok()) return ReportError(command.c_str(), g, rpc);
      if (header) {
        std::cout << std::setprecision(17) << "index,seed,ok,objective";
        for (const auto& n : response.parameter_names()) std::cout << "," << n;
        for (const auto& n : response.constraint_names()) std::cout << ",constraint." << n;
        for (const auto& n : response.metric_names()) std::cout << "," << n;
        std::cout << ",duration_s,failure\n";
        header = false;
      }
      for (const auto& row : response.evaluations()) {
        std::cout << row.index() << "," << row.seed() << "," << (row.ok() ? 1 : 0) << ","
                  << row.objective();
        for (double x : row.x()) std::cout << "," << x;
        for (int k = 0; k < response.constraint_names_size(); ++k) {
          std::cout << ",";
          if (k < row.constraints_size()) std::cout << row.constraints(k);
        }
        for (const auto& metric : response.metric_names()) {
          std::cout << ",";
          for (const auto& m : row.metrics()) {
            if (m.name() == metric) {
              std::cout << m.value();
              break;
            }
          }
        }
        std::string failure = row.failure();
        for (char& c : failure) {
          if (c == ',' || c == '\n') c = ';';
        }
        std::cout << "," << row.duration_s() << "," << failure << "\n";
      }
      request.set_page_token(response.next_page_token());
    } while (!request.page_token().empty());
    return kExitOk;
  }
  google::longrunning::Operation op;
  grpc::Status rpc;
  if (o.action == "wait") {
    // Until it is done: one WaitJob after another.
    do {
      grpc::ClientContext context;
      Interrupt::Register(&context);
      SetDeadline(context, kWaitSliceS + g.timeout_s);
      v1::WaitJobRequest request;
      request.set_name(name);
      request.set_timeout_s(kWaitSliceS);
      rpc = stub->WaitJob(&context, request, &op);
      Interrupt::Unregister();
    } while (rpc.ok() && !op.done() && !Interrupt::fired());
  } else {
    grpc::ClientContext context;
    SetDeadline(context, g.timeout_s);
    if (o.action == "cancel") {
      v1::CancelJobRequest request;
      request.set_name(name);
      rpc = stub->CancelJob(&context, request, &op);
    } else {
      v1::GetJobRequest request;
      request.set_name(name);
      rpc = stub->GetJob(&context, request, &op);
    }
  }
  if (!rpc.ok()) return ReportError(command.c_str(), g, rpc);
  const Job job(op);
  if (o.action == "result") {
    if (!job.has_result) {
      std::cerr << "kurmetctl jobs result: " << job.Summary() << ": no result "
                << (op.done() ? "(it did not succeed)" : "yet") << "\n";
      return kExitError;
    }
    PrintJob(g, job, true);
    const int front = WriteParetoCsv(job, o.pareto_csv_path, "jobs result");
    return std::max(front, WriteTunedFile(job, o.out_path, "jobs result"));
  }
  PrintJob(g, job, o.action != "cancel");
  return kExitOk;
}

}  // namespace kurmet::ctl
