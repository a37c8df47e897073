#include "tuner/job_store.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace kurmet::tuner {
namespace {

// 2: evaluations.residuals (a least-squares problem's), added to a version 1 database in
// place.
constexpr int kSchemaVersion = 2;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs(
  number INTEGER PRIMARY KEY AUTOINCREMENT,
  request_id TEXT UNIQUE,
  kind TEXT NOT NULL,
  spec TEXT NOT NULL,
  state TEXT NOT NULL,
  create_time REAL NOT NULL,
  start_time REAL NOT NULL DEFAULT 0,
  end_time REAL NOT NULL DEFAULT 0,
  resumes INTEGER NOT NULL DEFAULT 0,
  result TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '',
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  fingerprint TEXT NOT NULL DEFAULT '');
CREATE TABLE IF NOT EXISTS evaluations(
  job INTEGER NOT NULL REFERENCES jobs(number),
  idx INTEGER NOT NULL,
  x BLOB NOT NULL,
  seed INTEGER NOT NULL,
  ok INTEGER NOT NULL,
  failure TEXT NOT NULL,
  objective BLOB NOT NULL,
  constraints BLOB NOT NULL,
  metrics TEXT NOT NULL,
  duration_s REAL NOT NULL,
  residuals BLOB NOT NULL DEFAULT x'',
  PRIMARY KEY(job, idx));
)sql";

// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) Fail("prepare");
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void Bind(int i, double v) { sqlite3_bind_double(s_, i, v); }
  void Bind(int i, long v) { sqlite3_bind_int64(s_, i, v); }
  void Bind(int i, int v) { sqlite3_bind_int(s_, i, v); }
  void BindNull(int i) { sqlite3_bind_null(s_, i); }
  // Doubles as their bytes: read back bit for bit. An empty vector is an empty blob, not
  // NULL (which a null pointer would bind).
  void Bind(int i, const std::vector<double>& v) {
    static const double kNothing = 0;
    sqlite3_bind_blob(s_, i, v.empty() ? &kNothing : v.data(),
                      static_cast<int>(v.size() * sizeof(double)), SQLITE_TRANSIENT);
  }
  /// true: a row is ready.
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("step");
    return false;
  }
  std::string Text(int c) const {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(s_, c)))
             : std::string();
  }
  double Real(int c) const { return sqlite3_column_double(s_, c); }
  long Int(int c) const { return static_cast<long>(sqlite3_column_int64(s_, c)); }
  std::vector<double> Doubles(int c) const {
    const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(s_, c));
    std::vector<double> v(bytes / sizeof(double));
    if (!v.empty()) std::memcpy(v.data(), sqlite3_column_blob(s_, c), v.size() * sizeof(double));
    return v;
  }

 private:
  [[noreturn]] void Fail(const char* what) const {
    throw std::runtime_error(std::string("tuner database: ") + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

constexpr const char* kJobColumns =
    "number, request_id, kind, spec, state, create_time, start_time, end_time, resumes, "
    "result, error, cancel_requested, fingerprint";

StoredJob JobFromRow(const Statement& s) {
  StoredJob j;
  j.number = s.Int(0);
  j.request_id = s.Text(1);
  j.kind = s.Text(2);
  j.spec_json = s.Text(3);
  const auto state = JobStateFromName(s.Text(4));
  if (!state)
    throw std::runtime_error("tuner database: job " + std::to_string(j.number) +
                             " has an unknown state '" + s.Text(4) + "'");
  j.state = *state;
  j.create_time = s.Real(5);
  j.start_time = s.Real(6);
  j.end_time = s.Real(7);
  j.resumes = static_cast<int>(s.Int(8));
  j.result_json = s.Text(9);
  j.error = s.Text(10);
  j.cancel_requested = s.Int(11) != 0;
  j.fingerprint = s.Text(12);
  return j;
}

}  // namespace

const char* JobStateName(JobState state) {
  switch (state) {
    case JobState::kQueued:
      return "queued";
    case JobState::kRunning:
      return "running";
    case JobState::kSucceeded:
      return "succeeded";
    case JobState::kFailed:
      return "failed";
    case JobState::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

std::optional<JobState> JobStateFromName(const std::string& name) {
  for (JobState s : {JobState::kQueued, JobState::kRunning, JobState::kSucceeded, JobState::kFailed,
                     JobState::kCancelled}) {
    if (name == JobStateName(s)) return s;
  }
  return std::nullopt;
}

bool IsFinal(JobState state) {
  return state == JobState::kSucceeded || state == JobState::kFailed ||
         state == JobState::kCancelled;
}

JobStore::JobStore(const std::filesystem::path& path)
    : path_(path.empty() ? ":memory:" : path.string()) {
  if (!path.empty()) {
    // One process at a time: two would both resume the same jobs.
    const std::string lock_path = path_ + ".lock";
    lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0) {
      throw std::runtime_error(lock_path +
                               ": cannot open the tuner database's lock: " + std::strerror(errno));
    }
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(lock_fd_);
      lock_fd_ = -1;
      throw std::runtime_error(path_ +
                               ": the tuner database is in use by another process (a "
                               "kurmetd or kurmetctl --local on the same --data-dir)");
    }
  }
  if (sqlite3_open_v2(path_.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    throw std::runtime_error(path_ + ": cannot open the tuner database: " + message);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    if (!path.empty()) Execute("PRAGMA journal_mode=WAL");
    Execute("PRAGMA synchronous=NORMAL");
    Execute("PRAGMA foreign_keys=ON");
    Statement version(db_, "PRAGMA user_version");
    version.Step();
    const long found = version.Int(0);
    if (found != 0 && found != 1 && found != kSchemaVersion) {
      throw std::runtime_error("schema version " + std::to_string(found) + ", this build reads " +
                               "1 to " + std::to_string(kSchemaVersion));
    }
    // One transaction: a crash part way leaves the file as it was.
    Execute("BEGIN IMMEDIATE");
    try {
      if (found == 1) {
        Execute("ALTER TABLE evaluations ADD COLUMN residuals BLOB NOT NULL DEFAULT x''");
      }
      Execute(kSchema);
      Execute(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
      Execute("COMMIT");
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  } catch (const std::exception& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    if (lock_fd_ >= 0) ::close(lock_fd_);
    throw std::runtime_error(path_ + ": not a kurmet tuner database (" + e.what() + ")");
  }
}

JobStore::~JobStore() {
  sqlite3_close(db_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void JobStore::Execute(const char* sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "error";
    sqlite3_free(message);
    throw std::runtime_error("tuner database: " + text);
  }
}

std::pair<StoredJob, bool> JobStore::Insert(StoredJob job) {
  std::lock_guard lock(mutex_);
  if (!job.request_id.empty()) {
    Statement find(
        db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE request_id = ?1").c_str());
    find.Bind(1, job.request_id);
    if (find.Step()) return {JobFromRow(find), false};
  }
  Statement insert(db_,
                   "INSERT INTO jobs(request_id, kind, spec, state, create_time) "
                   "VALUES(?1, ?2, ?3, ?4, ?5)");
  if (job.request_id.empty()) {
    insert.BindNull(1);
  } else {
    insert.Bind(1, job.request_id);
  }
  insert.Bind(2, job.kind);
  insert.Bind(3, job.spec_json);
  insert.Bind(4, std::string(JobStateName(job.state)));
  insert.Bind(5, job.create_time);
  insert.Step();
  job.number = static_cast<long>(sqlite3_last_insert_rowid(db_));
  return {job, true};
}

std::optional<StoredJob> JobStore::Get(long number) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE number = ?1").c_str());
  s.Bind(1, number);
  if (!s.Step()) return std::nullopt;
  return JobFromRow(s);
}

std::vector<StoredJob> JobStore::List() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs ORDER BY number").c_str());
  std::vector<StoredJob> jobs;
  while (s.Step()) jobs.push_back(JobFromRow(s));
  return jobs;
}

void JobStore::Update(const StoredJob& job) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "UPDATE jobs SET state = ?2, start_time = ?3, end_time = ?4, resumes = ?5, "
              "result = ?6, error = ?7, cancel_requested = ?8, fingerprint = ?9 "
              "WHERE number = ?1");
  s.Bind(1, job.number);
  s.Bind(2, std::string(JobStateName(job.state)));
  s.Bind(3, job.start_time);
  s.Bind(4, job.end_time);
  s.Bind(5, job.resumes);
  s.Bind(6, job.result_json);
  s.Bind(7, job.error);
  s.Bind(8, job.cancel_requested ? 1 : 0);
  s.Bind(9, job.fingerprint);
  s.Step();
}

void JobStore::AppendEvaluation(long job, const EvaluationRecord& r) {
  nlohmann::json metrics = nlohmann::json::array();
  for (const auto& [name, value] : r.evaluation.metrics) metrics.push_back({name, value});
  std::lock_guard lock(mutex_);
  Statement s(
      db_,
      "INSERT INTO evaluations(job, idx, x, seed, ok, failure, objective, constraints, "
      "metrics, duration_s, residuals) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
  s.Bind(1, job);
  s.Bind(2, r.index);
  s.Bind(3, r.x);
  s.Bind(4, static_cast<long>(r.seed));  // the same 64 bits, read back the same way
  s.Bind(5, r.evaluation.ok ? 1 : 0);
  s.Bind(6, r.evaluation.failure);
  s.Bind(7, std::vector<double>{r.evaluation.objective});  // NaN included, bit for bit
  s.Bind(8, r.evaluation.constraints);
  s.Bind(9, metrics.dump());
  s.Bind(10, r.duration_s);
  s.Bind(11, r.evaluation.residuals);
  s.Step();
}

std::vector<EvaluationRecord> JobStore::Evaluations(long job, int after_index, int limit) const {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT idx, x, seed, ok, failure, objective, constraints, metrics, duration_s, "
              "residuals "
              "FROM evaluations WHERE job = ?1 AND idx > ?2 ORDER BY idx LIMIT ?3");
  s.Bind(1, job);
  s.Bind(2, after_index);
  s.Bind(3, limit > 0 ? limit : -1);
  std::vector<EvaluationRecord> records;
  while (s.Step()) {
    EvaluationRecord r;
    r.index = static_cast<int>(s.Int(0));
    r.x = s.Doubles(1);
    r.seed = static_cast<std::uint64_t>(s.Int(2));
    r.evaluation.ok = s.Int(3) != 0;
    r.evaluation.failure = s.Text(4);
    const std::vector<double> objective = s.Doubles(5);
    r.evaluation.objective =
        objective.empty() ? std::numeric_limits<double>::quiet_NaN() : objective.front();
    r.evaluation.constraints = s.Doubles(6);
    for (const auto& m : nlohmann::json::parse(s.Text(7))) {
      // A metric that was not a number is stored as null.
      r.evaluation.metrics.emplace_back(
          m.at(0).get<std::string>(),
          m.at(1).is_number() ? m.at(1).get<double>() : std::numeric_limits<double>::quiet_NaN());
    }
    r.duration_s = s.Real(8);
    r.evaluation.residuals = s.Doubles(9);
    records.push_back(std::move(r));
  }
  return records;
}

int JobStore::EvaluationCount(long job) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM evaluations WHERE job = ?1");
  s.Bind(1, job);
  s.Step();
  return static_cast<int>(s.Int(0));
}

}  // namespace kurmet::tuner
