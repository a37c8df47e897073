#include "tuner/job_manager.hpp"

#include <spdlog/spdlog.h>

#include <charconv>

#include "tuner/batch_evaluator.hpp"
#include "tuner/mpi_evaluator.hpp"

namespace kurmet::tuner {
namespace {

constexpr const char* kNamePrefix = "operations/tune-";

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// What a finished job's result says of its best, for its snapshot.
void BestFromResult(JobSnapshot& s) {
  if (s.job.result_json.empty()) return;
  try {
    const nlohmann::json r = nlohmann::json::parse(s.job.result_json);
    s.has_best = r.value("evaluations", 0) > 0;
    s.best_objective =
        r.at("best_objective").is_number() ? r.at("best_objective").get<double>() : 0.0;
    s.best_feasible = r.value("constraints_ok", false);
    for (const auto& m : r.at("metrics")) {
      if (m.at(1).is_number()) s.best_metrics.emplace_back(m.at(0), m.at(1).get<double>());
    }
  } catch (const nlohmann::json::exception&) {
    // An unreadable result leaves the snapshot without a best; the result text is kept.
  }
}

}  // namespace

std::string JobManager::NameOf(long number) {
  return kNamePrefix + std::to_string(number);
}

std::optional<long> JobManager::NumberOf(const std::string& name) {
  const std::string prefix = kNamePrefix;
  if (name.size() <= prefix.size() || name.size() > prefix.size() + 18 ||
      name.compare(0, prefix.size(), prefix) != 0) {
    return std::nullopt;
  }
  long number = 0;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size();
  const auto [end, error] = std::from_chars(first, last, number);
  if (error != std::errc() || end != last || number < 1) return std::nullopt;
  return number;
}

JobManager::JobManager(JobStore& store, JobManagerOptions options)
    : store_(store), options_(std::move(options)) {
  for (StoredJob& stored : store_.List()) {
    auto entry = std::make_unique<Entry>();
    JobSnapshot& s = entry->snapshot;
    s.job = std::move(stored);
    s.name = NameOf(s.job.number);
    s.evaluations_done = store_.EvaluationCount(s.job.number);
    try {
      s.spec = JobSpecFromJson(nlohmann::json::parse(s.job.spec_json));
    } catch (const std::exception& e) {
      if (!IsFinal(s.job.state)) {
        s.job.state = JobState::kFailed;
        s.job.error = std::string("its stored spec cannot be read: ") + e.what();
        s.job.end_time = Now();
        Commit(s.job);
      }
    }
    BestFromResult(s);
    if (!IsFinal(s.job.state) && s.job.cancel_requested) {
      s.job.state = JobState::kCancelled;
      s.job.error = "cancelled by request; the server stopped before the job ended";
      s.job.end_time = Now();
      Commit(s.job);
    }
    if (!IsFinal(s.job.state)) {
      queue_.push_back(s.job.number);
      spdlog::info("tuner: {} ({}) will resume from {} recorded evaluations", s.name,
                   JobStateName(s.job.state), s.evaluations_done);
    }
    jobs_.emplace(s.job.number, std::move(entry));
  }
  for (int i = 0; i < std::max(1, options_.max_concurrent); ++i) {
    threads_.emplace_back([this] { Work(); });
  }
}

JobManager::~JobManager() {
  Shutdown();
}

void JobManager::Shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  stop_jobs_ = true;
  changed_.notify_all();
  for (std::thread& t : threads_) t.join();
}

JobSnapshot JobManager::Submit(const JobSpec& submitted, const std::string& request_id) {
  const auto existing = [&]() -> std::optional<JobSnapshot> {
    if (request_id.empty()) return std::nullopt;
    for (const auto& [number, entry] : jobs_) {
      if (entry->snapshot.job.request_id == request_id) return entry->snapshot;
    }
    return std::nullopt;
  };
  {
    std::lock_guard lock(mutex_);
    if (auto found = existing()) return *found;
  }
  // Every input loads, or InvalidJob. A kind that knows its evaluations (train) sets them.
  JobSpec spec = submitted;
  const int total = MakeJobProblem(spec, options_.environment).evaluations_total;
  if (total > 0) spec.optimiser.max_evaluations = total;
  std::lock_guard lock(mutex_);
  if (auto found = existing()) return *found;
  if (stopping_) throw ShuttingDown("the server is shutting down; submit the job again later");
  if (static_cast<int>(queue_.size()) >= options_.max_queued) {
    throw QueueFull(std::to_string(queue_.size()) +
                    " jobs are queued, the most the server takes (" +
                    std::to_string(options_.max_queued) + ", --max-queued-jobs)");
  }
  StoredJob job;
  job.request_id = request_id;
  job.kind = spec.kind;
  job.spec_json = JobSpecToJson(spec).dump();
  job.create_time = Now();
  auto entry = std::make_unique<Entry>();
  JobSnapshot& s = entry->snapshot;
  s.job = store_.Insert(std::move(job)).first;
  s.spec = spec;
  s.name = NameOf(s.job.number);
  const JobSnapshot snapshot = s;
  queue_.push_back(s.job.number);
  jobs_.emplace(s.job.number, std::move(entry));
  changed_.notify_all();
  spdlog::info("tuner: {} queued ({}, {}, at most {} evaluations)", snapshot.name, spec.kind,
               spec.optimiser.algorithm, spec.optimiser.max_evaluations);
  return snapshot;
}

std::optional<JobSnapshot> JobManager::Get(long number) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(number);
  if (it == jobs_.end()) return std::nullopt;
  return it->second->snapshot;
}

std::vector<JobSnapshot> JobManager::List() const {
  std::lock_guard lock(mutex_);
  std::vector<JobSnapshot> all;
  for (const auto& [number, entry] : jobs_) all.push_back(entry->snapshot);
  return all;
}

std::optional<JobSnapshot> JobManager::Cancel(long number) {
  std::unique_lock lock(mutex_);
  const auto it = jobs_.find(number);
  if (it == jobs_.end()) return std::nullopt;
  Entry& entry = *it->second;
  if (IsFinal(entry.snapshot.job.state)) return entry.snapshot;
  entry.cancel_requested = true;
  entry.snapshot.job.cancel_requested = true;
  const auto queued = std::find(queue_.begin(), queue_.end(), number);
  if (queued != queue_.end()) {
    queue_.erase(queued);
    entry.snapshot.job.state = JobState::kCancelled;
    entry.snapshot.job.error = "cancelled by request before it ran";
    entry.snapshot.job.end_time = Now();
  }
  ++entry.snapshot.version;
  Commit(entry.snapshot.job);  // a cancel survives a restart: the job does not resume
  changed_.notify_all();
  return entry.snapshot;
}

std::optional<JobSnapshot> JobManager::WaitForChange(
    long number, long after_version, std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  const auto it = jobs_.find(number);
  if (it == jobs_.end()) return std::nullopt;
  const Entry& entry = *it->second;
  changed_.wait_until(lock, deadline, [&] {
    return entry.snapshot.version > after_version || IsFinal(entry.snapshot.job.state) || stopping_;
  });
  return entry.snapshot;
}

bool JobManager::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

const JobEnvironment& JobManager::environment() const {
  return options_.environment;
}

std::vector<EvaluationRecord> JobManager::Evaluations(long number, int after_index,
                                                      int limit) const {
  return store_.Evaluations(number, after_index, limit);
}

void JobManager::Work() {
  for (;;) {
    Entry* entry = nullptr;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      entry = jobs_.at(queue_.front()).get();
      queue_.pop_front();
    }
    Run(*entry);
  }
}

void JobManager::Publish(Entry& entry, const std::function<void(JobSnapshot&)>& change) {
  {
    std::lock_guard lock(mutex_);
    change(entry.snapshot);
    ++entry.snapshot.version;
  }
  changed_.notify_all();
}

void JobManager::Commit(const StoredJob& job) {
  try {
    store_.Update(job);
  } catch (const std::exception& e) {
    // The job goes on in memory; what the store missed is logged (a full disk, a lock held
    // too long). At the next start the job is as the store last had it.
    spdlog::error("tuner: {}: the store did not take its state: {}", NameOf(job.number), e.what());
  }
}

void JobManager::Run(Entry& entry) {
  const long number = entry.snapshot.job.number;
  JobSpec spec;
  StoredJob job;
  Publish(entry, [&](JobSnapshot& s) {
    s.job.state = JobState::kRunning;
    if (s.job.start_time == 0) {
      s.job.start_time = Now();
    } else {
      ++s.job.resumes;  // it ran before the server stopped
    }
    s.evaluations_done = 0;
    s.evaluation_seconds = 0;
    s.has_best = false;
    spec = s.spec;
    job = s.job;
  });
  // The job as it ends, committed to the store before anyone is shown it.
  const auto finish = [&](const std::function<void(StoredJob&)>& change) {
    StoredJob done = Get(number)->job;
    change(done);
    done.end_time = Now();
    Commit(done);
    Publish(entry, [&](JobSnapshot& s) { s.job = done; });
    spdlog::info("tuner: {} {}{}", NameOf(number), JobStateName(done.state),
                 done.error.empty() ? "" : ": " + done.error);
  };
  try {
    const JobProblem jp = MakeJobProblem(spec, options_.environment);
    if (job.fingerprint.empty()) {
      job.fingerprint = jp.fingerprint;
    } else if (job.fingerprint != jp.fingerprint) {
      throw std::runtime_error(
          "the server's configuration for this job (its plant, hopping or jump files, or "
          "their overrides) changed since it started: it cannot resume; submit it again");
    }
    // A training's evaluations are its rules, counted again: the file may have changed
    // while it was queued (a resume on other inputs fails above).
    if (jp.evaluations_total > 0) spec.optimiser.max_evaluations = jp.evaluations_total;
    Publish(entry, [&](JobSnapshot& s) {
      s.job.fingerprint = job.fingerprint;
      s.spec.optimiser.max_evaluations = spec.optimiser.max_evaluations;
    });
    Commit(Get(number)->job);
    OptimiseHooks hooks;
    hooks.cancelled = [&] { return entry.cancel_requested || stop_jobs_; };
    std::unique_ptr<MpiEvaluator> mpi;
    if (spec.backend == "mpi") {
      const JobEnvironment& env = options_.environment;
      mpi = std::make_unique<MpiEvaluator>(
          MpiLaunch{env.mpi_launcher, env.worker_path, ResolveWorkers(spec.optimiser.workers)},
          spec, env);
      hooks.batch_evaluator = [&](const std::vector<EvaluationRecord*>& batch,
                                  const std::function<void(EvaluationRecord&)>& done) {
        mpi->Evaluate(batch, done, hooks.cancelled);
      };
    }
    hooks.recorded = store_.Evaluations(number);
    const int replayed = static_cast<int>(hooks.recorded.size());
    Publish(entry, [&](JobSnapshot& s) { s.evaluations_replayed = replayed; });
    const auto run_start = std::chrono::steady_clock::now();
    hooks.finished = [&](const EvaluationRecord& r) { store_.AppendEvaluation(number, r); };
    hooks.progress = [&](const EvaluationRecord& latest, const EvaluationRecord& best) {
      Publish(entry, [&](JobSnapshot& s) {
        s.evaluations_done = latest.index;
        s.evaluation_seconds += latest.duration_s;
        s.run_wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        s.has_best = true;
        s.best_objective = best.evaluation.objective;
        s.best_feasible = Violation(best.evaluation) <= 0.0;
        s.best_metrics = best.evaluation.metrics;
      });
    };
    const OptimiseResult r = jp.run ? jp.run(hooks) : Optimise(*jp.problem, spec.optimiser, hooks);
    if (r.stop_reason == "cancelled" && !entry.cancel_requested) {
      spdlog::info(
          "tuner: {} stopped by the shutdown after {} evaluations; it resumes at the "
          "next start",
          NameOf(number), r.evaluations);
      return;  // still running in the store
    }
    const std::string result = JobResult(jp, r).dump();
    finish([&](StoredJob& done) {
      done.result_json = result;
      if (r.stop_reason == "cancelled") {
        done.state = JobState::kCancelled;
        done.error = "cancelled by request after " + std::to_string(r.evaluations) + " evaluations";
      } else {
        done.state = JobState::kSucceeded;
      }
    });
  } catch (const std::exception& e) {
    finish([&](StoredJob& done) {
      done.state = JobState::kFailed;
      done.error = e.what();
    });
  }
}

}  // namespace kurmet::tuner
