#include "server/tuner_proto.hpp"

#include <google/protobuf/util/time_util.h>

#include <cmath>

namespace kurmet::server {
namespace {

constexpr int kDefaultMaxEvaluations = 300;

google::protobuf::Timestamp Time(double seconds_since_epoch) {
  return google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
      static_cast<std::int64_t>(seconds_since_epoch * 1e9));
}

void AddValues(const nlohmann::json& pairs,
               google::protobuf::RepeatedPtrField<v1::NamedValue>* out) {
  for (const auto& p : pairs) {
    v1::NamedValue* v = out->Add();
    v->set_name(p.at(0).get<std::string>());
    v->set_value(p.at(1).is_number() ? p.at(1).get<double>() : std::nan(""));
  }
}

double Number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : std::nan("");
}

v1::TuningResult ResultToProto(const std::string& result_json) {
  v1::TuningResult r;
  const nlohmann::json j = nlohmann::json::parse(result_json);
  r.set_evaluations(j.value("evaluations", 0));
  r.set_stop_reason(j.value("stop_reason", ""));
  r.set_constraints_ok(j.value("constraints_ok", false));
  r.set_best_index(j.value("best_index", 0));
  r.set_best_objective(Number(j, "best_objective"));
  AddValues(j.at("best_params"), r.mutable_best_params());
  AddValues(j.at("constraints"), r.mutable_constraints());
  AddValues(j.at("metrics"), r.mutable_metrics());
  r.set_primary_height_m(Number(j, "primary_height_m"));
  r.set_baseline_primary_height_m(Number(j, "baseline_primary_height_m"));
  r.set_baseline_constraints_ok(j.value("baseline_constraints_ok", false));
  r.set_params_yaml(j.value("params_yaml", ""));
  r.set_thrust_at_reference_motor_rad(Number(j, "thrust_at_reference_motor_rad"));
  r.set_baseline_thrust_at_reference_motor_rad(Number(j, "baseline_thrust_at_reference_motor_rad"));
  r.set_stable_height_span_m(Number(j, "stable_height_span_m"));
  r.set_baseline_stable_height_span_m(Number(j, "baseline_stable_height_span_m"));
  r.set_rulebase_json(j.value("rulebase_json", ""));
  r.set_rules(j.value("rules", 0));
  r.set_rules_converged(j.value("rules_converged", 0));
  for (const auto& rule : j.value("unconverged_rules", nlohmann::json::array())) {
    r.add_unconverged_rules(rule.get<std::string>());
  }
  r.set_test_hops(j.value("test_hops", 0));
  r.set_adaptation_json(j.value("adaptation_json", ""));
  r.set_adapted_rules(j.value("adapted_rules", 0));
  if (j.contains("fitted")) {
    // In the problem's order (best_params'), not the JSON object's.
    for (const auto& param : j.at("best_params")) {
      const std::string key = param.at(0).get<std::string>();
      if (!j.at("fitted").contains(key)) continue;
      const nlohmann::json& f = j.at("fitted").at(key);
      v1::FittedParameter* p = r.add_fitted();
      p->set_key(key);
      p->set_value(Number(f, "value"));
      p->set_start(Number(f, "start"));
      const nlohmann::json& ci = f.at("ci95");
      p->set_ci95_low(ci.at(0).is_number() ? ci.at(0).get<double>() : std::nan(""));
      p->set_ci95_high(ci.at(1).is_number() ? ci.at(1).get<double>() : std::nan(""));
      p->set_identifiable(f.value("identifiable", false));
      p->set_why(f.value("why", ""));
    }
  }
  r.set_residual_rms(Number(j, "residual_rms"));
  r.set_simulation_noise_rms(Number(j, "simulation_noise_rms"));
  r.set_plant_yaml(j.value("plant_yaml", ""));
  if (j.contains("pareto_front")) {
    for (const nlohmann::json& point : j.at("pareto_front")) {
      v1::ParetoPoint* p = r.add_pareto_front();
      p->set_index(point.at("index").get<int>());
      AddValues(point.at("params"), p->mutable_params());
      AddValues(point.at("objectives"), p->mutable_objectives());
    }
    r.set_pareto_front_total(j.value("pareto_front_total", r.pareto_front_size()));
  }
  return r;
}

}  // namespace

tuner::JobSpec JobSpecFromProto(const v1::JobSpec& p) {
  tuner::JobSpec spec;
  switch (p.kind_case()) {
    case v1::JobSpec::kJump:
      spec.kind = "jump";
      spec.params_yaml = p.jump().params_yaml();
      spec.plant_set.assign(p.jump().plant_set().begin(), p.jump().plant_set().end());
      spec.launches.assign(p.jump().launches().begin(), p.jump().launches().end());
      break;
    case v1::JobSpec::kHop: {
      const v1::HopTuningSpec& h = p.hop();
      spec.kind = "hop";
      spec.params_yaml = h.params_yaml();
      spec.plant_set.assign(h.plant_set().begin(), h.plant_set().end());
      if (!h.objective().empty()) spec.hop.objective = h.objective();
      if (h.has_reference_height_m()) spec.hop.reference_height_m = h.reference_height_m();
      spec.hop.thrust_levels_motor_rad.assign(h.thrust_levels_motor_rad().begin(),
                                              h.thrust_levels_motor_rad().end());
      break;
    }
    case v1::JobSpec::kTrain:
      spec.kind = "train";
      spec.optimiser.algorithm.clear();
      if (p.max_evaluations() != 0) {
        throw tuner::InvalidJob("max_evaluations",
                                "a training job takes none: its rules times its passes");
      }
      spec.params_yaml = p.train().params_yaml();
      spec.plant_set.assign(p.train().plant_set().begin(), p.train().plant_set().end());
      break;
    case v1::JobSpec::kAdapt: {
      const v1::AdaptationSpec& a = p.adapt();
      spec.kind = "adapt";
      spec.optimiser.algorithm.clear();
      if (p.max_evaluations() != 0) {
        throw tuner::InvalidJob("max_evaluations", "an adaptation job takes none: its runs");
      }
      spec.adapt.profile_yaml = a.profile_yaml();
      spec.adapt.rulebase_json = a.rulebase_json();
      spec.adapt.adaptation_json = a.adaptation_json();
      if (a.runs() != 0) spec.adapt.runs = a.runs();
      if (a.has_start_height_m()) spec.adapt.start_height_m = a.start_height_m();
      spec.params_yaml = a.hopping_yaml();
      spec.plant_set.assign(a.plant_set().begin(), a.plant_set().end());
      break;
    }
    case v1::JobSpec::kCalibrate: {
      const v1::CalibrationSpec& c = p.calibrate();
      spec.kind = "calibrate";
      spec.optimiser.algorithm = "ipopt";
      spec.calibration.log_csv = c.log_csv();
      spec.calibration.fit.assign(c.fit().begin(), c.fit().end());
      if (c.has_torso_height_m()) spec.calibration.torso_height_m = c.torso_height_m();
      if (c.has_thigh_deg()) spec.calibration.thigh_deg = c.thigh_deg();
      if (c.has_shank_deg()) spec.calibration.shank_deg = c.shank_deg();
      if (c.stride() != 0) spec.calibration.stride = c.stride();
      spec.plant_set.assign(c.plant_set().begin(), c.plant_set().end());
      break;
    }
    case v1::JobSpec::KIND_NOT_SET:
      throw tuner::InvalidJob("kind",
                              "no kind is set; set one of: jump, hop, calibrate, train, adapt");
  }
  tuner::OptimiserSettings& o = spec.optimiser;
  if (!p.algorithm().empty()) o.algorithm = p.algorithm();
  o.max_evaluations = p.max_evaluations() == 0 ? kDefaultMaxEvaluations : p.max_evaluations();
  o.max_seconds = p.max_seconds();
  o.seed = p.seed() == 0 ? 1 : p.seed();
  if (p.has_target_objective()) o.target_objective = p.target_objective();
  o.max_stall_evaluations = p.max_stall_evaluations();
  o.evaluation_timeout_s = p.evaluation_timeout_s();
  o.workers = p.workers();
  if (!p.backend().empty()) spec.backend = p.backend();
  o.population = p.population();
  o.extra_objectives.assign(p.extra_objectives().begin(), p.extra_objectives().end());
  tuner::CheckJobSpec(spec);
  return spec;
}

v1::JobSpec JobSpecToProto(const tuner::JobSpec& spec) {
  v1::JobSpec p;
  if (spec.kind == "jump") {
    p.mutable_jump()->set_params_yaml(spec.params_yaml);
    for (const std::string& s : spec.plant_set) p.mutable_jump()->add_plant_set(s);
    for (const std::string& s : spec.launches) p.mutable_jump()->add_launches(s);
  } else if (spec.kind == "hop") {
    v1::HopTuningSpec* h = p.mutable_hop();
    h->set_params_yaml(spec.params_yaml);
    for (const std::string& s : spec.plant_set) h->add_plant_set(s);
    h->set_objective(spec.hop.objective);
    h->set_reference_height_m(spec.hop.reference_height_m);
    for (double v : spec.hop.thrust_levels_motor_rad) h->add_thrust_levels_motor_rad(v);
  } else if (spec.kind == "train") {
    p.mutable_train()->set_params_yaml(spec.params_yaml);
    for (const std::string& s : spec.plant_set) p.mutable_train()->add_plant_set(s);
  } else if (spec.kind == "adapt") {
    v1::AdaptationSpec* a = p.mutable_adapt();
    // The texts are the job's inputs, kept with it; the metadata carries their sizes.
    const auto size = [](const std::string& text) {
      return text.empty() ? std::string() : "(" + std::to_string(text.size()) + " bytes)";
    };
    a->set_profile_yaml(spec.adapt.profile_yaml);
    a->set_rulebase_json(size(spec.adapt.rulebase_json));
    a->set_adaptation_json(size(spec.adapt.adaptation_json));
    a->set_runs(spec.adapt.runs);
    a->set_start_height_m(spec.adapt.start_height_m);
    a->set_hopping_yaml(size(spec.params_yaml));
    for (const std::string& s : spec.plant_set) a->add_plant_set(s);
  } else if (spec.kind == "calibrate") {
    v1::CalibrationSpec* c = p.mutable_calibrate();
    // The log is the job's input, kept with it; the metadata carries its size, not its text
    // (every watch update would repeat megabytes).
    c->set_log_csv("(" + std::to_string(spec.calibration.log_csv.size()) + " bytes)");
    for (const std::string& key : spec.calibration.fit) c->add_fit(key);
    c->set_torso_height_m(spec.calibration.torso_height_m);
    c->set_thigh_deg(spec.calibration.thigh_deg);
    c->set_shank_deg(spec.calibration.shank_deg);
    c->set_stride(spec.calibration.stride);
    for (const std::string& s : spec.plant_set) c->add_plant_set(s);
  }
  const tuner::OptimiserSettings& o = spec.optimiser;
  p.set_algorithm(o.algorithm);
  p.set_max_evaluations(o.max_evaluations);
  p.set_max_seconds(o.max_seconds);
  p.set_seed(o.seed);
  if (!std::isnan(o.target_objective)) p.set_target_objective(o.target_objective);
  p.set_max_stall_evaluations(o.max_stall_evaluations);
  p.set_evaluation_timeout_s(o.evaluation_timeout_s);
  p.set_workers(o.workers);
  p.set_backend(spec.backend);
  p.set_population(o.population);
  for (const std::string& objective : o.extra_objectives) p.add_extra_objectives(objective);
  return p;
}

std::string RequestFieldOf(const tuner::InvalidJob& error, const v1::JobSpec& requested) {
  const std::string kind = requested.kind_case() == v1::JobSpec::kCalibrate ? "calibrate"
                           : requested.kind_case() == v1::JobSpec::kHop     ? "hop"
                           : requested.kind_case() == v1::JobSpec::kTrain   ? "train"
                           : requested.kind_case() == v1::JobSpec::kAdapt   ? "adapt"
                                                                            : "jump";
  const std::string& f = error.field();
  if (f == "kind") return "spec.jump";
  if (f == "backend") return "spec.backend";
  // An adaptation's hopping configuration is the spec's params_yaml.
  if (kind == "adapt" && f == "params_yaml") return "spec.adapt.hopping_yaml";
  static const char* const kKindFields[] = {
      "params_yaml",   "plant_set",     "launches",           "log_csv",
      "fit",           "stride",        "torso_height_m",     "thigh_deg",
      "shank_deg",     "objective",     "reference_height_m", "thrust_levels_motor_rad",
      "profile_yaml",  "rulebase_json", "adaptation_json",    "runs",
      "start_height_m"};
  for (const char* k : kKindFields) {
    if (f == k) return "spec." + kind + "." + f;
  }
  return "spec." + f;
}

v1::JobState JobStateToProto(tuner::JobState state) {
  switch (state) {
    case tuner::JobState::kQueued:
      return v1::JOB_STATE_QUEUED;
    case tuner::JobState::kRunning:
      return v1::JOB_STATE_RUNNING;
    case tuner::JobState::kSucceeded:
      return v1::JOB_STATE_SUCCEEDED;
    case tuner::JobState::kFailed:
      return v1::JOB_STATE_FAILED;
    case tuner::JobState::kCancelled:
      return v1::JOB_STATE_CANCELLED;
  }
  return v1::JOB_STATE_UNSPECIFIED;
}

google::longrunning::Operation JobToOperation(const tuner::JobSnapshot& s) {
  google::longrunning::Operation op;
  op.set_name(s.name);
  v1::TuningMetadata m;
  m.set_kind(s.job.kind);
  m.set_state(JobStateToProto(s.job.state));
  *m.mutable_spec() = JobSpecToProto(s.spec);
  m.set_request_id(s.job.request_id);
  m.set_evaluations_done(s.evaluations_done);
  m.set_max_evaluations(s.spec.optimiser.max_evaluations);
  m.set_evaluations_replayed(s.evaluations_replayed);
  m.set_resumes(s.job.resumes);
  m.set_has_best(s.has_best);
  m.set_best_objective(s.best_objective);
  m.set_best_constraints_ok(s.best_feasible);
  for (const auto& [name, value] : s.best_metrics) {
    v1::NamedValue* v = m.add_best_metrics();
    v->set_name(name);
    v->set_value(value);
  }
  m.set_evaluation_seconds(s.evaluation_seconds);
  const int run = s.evaluations_done - s.evaluations_replayed;
  if (s.job.state == tuner::JobState::kRunning && run > 0) {
    // The evaluation budget at the wall-clock pace of this run's own evaluations (replayed
    // ones take no time; parallel ones overlap).
    const double per_evaluation = s.run_wall_seconds / run;
    m.set_eta_s(per_evaluation *
                std::max(0, s.spec.optimiser.max_evaluations - s.evaluations_done));
  }
  *m.mutable_create_time() = Time(s.job.create_time);
  if (s.job.start_time > 0) *m.mutable_start_time() = Time(s.job.start_time);
  if (s.job.end_time > 0) *m.mutable_end_time() = Time(s.job.end_time);
  op.mutable_metadata()->PackFrom(m);
  op.set_done(tuner::IsFinal(s.job.state));
  if (s.job.state == tuner::JobState::kSucceeded) {
    try {
      op.mutable_response()->PackFrom(ResultToProto(s.job.result_json));
    } catch (const std::exception& e) {
      *op.mutable_error() = ToRpcStatus(
          ServiceError{grpc::StatusCode::DATA_LOSS,
                       reason::kJobFailed,
                       std::string("the job's stored result cannot be read: ") + e.what(),
                       {{"operation", s.name}}});
    }
  } else if (s.job.state == tuner::JobState::kCancelled) {
    *op.mutable_error() = ToRpcStatus(ServiceError{
        grpc::StatusCode::CANCELLED, reason::kJobCancelled, s.job.error, {{"operation", s.name}}});
  } else if (s.job.state == tuner::JobState::kFailed) {
    *op.mutable_error() = ToRpcStatus(ServiceError{
        grpc::StatusCode::INTERNAL, reason::kJobFailed, s.job.error, {{"operation", s.name}}});
  }
  return op;
}

}  // namespace kurmet::server
