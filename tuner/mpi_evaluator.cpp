#include "tuner/mpi_evaluator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "tuner/evaluation_wire.hpp"
#include "tuner/run_book.hpp"

extern char** environ;

namespace kurmet::tuner {

std::string WorkerSpec(const JobSpec& spec, const JobEnvironment& env) {
  nlohmann::json j;
  j["spec"] = JobSpecToJson(spec);
  j["environment"] = {{"config_dir", env.config_dir.string()},
                      {"plant_path", env.plant_path},
                      {"plant_set", env.plant_set},
                      {"integrator", env.integrator}};
  return j.dump();
}

void ParseWorkerSpec(const std::string& text, JobSpec& spec, JobEnvironment& env) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    spec = JobSpecFromJson(j.at("spec"));
    const nlohmann::json& e = j.at("environment");
    env.config_dir = e.at("config_dir").get<std::string>();
    env.plant_path = e.at("plant_path").get<std::string>();
    env.plant_set = e.at("plant_set").get<std::vector<std::string>>();
    env.integrator = e.at("integrator").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not a worker spec: ") + e.what());
  }
}

namespace {

constexpr int kCancelLookMs = 200;

// Waits up to `grace` for the child; false if it still runs.
bool WaitExit(pid_t pid, std::chrono::steady_clock::duration grace) {
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

MpiEvaluator::MpiEvaluator(const MpiLaunch& launch, const JobSpec& spec,
                           const JobEnvironment& environment)
    : exit_grace_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(std::max(0.0, launch.exit_grace_s)))),
      spec_(WorkerSpec(spec, environment)) {
  if (launch.workers < 1) throw std::runtime_error("MPI: at least one worker is needed");
  if (launch.launcher.empty()) throw std::runtime_error("MPI: no launcher (mpirun) given");
  // A write to a relay that died must be an error, not a signal that ends the server.
  ::signal(SIGPIPE, SIG_IGN);
  int in[2], out[2];
  // Close-on-exec: another job's launcher must not inherit these pipes (it would keep
  // this relay's stdin open).
  if (::pipe2(in, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("MPI: pipe: ") + std::strerror(errno));
  }
  if (::pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    throw std::runtime_error(std::string("MPI: pipe: ") + std::strerror(errno));
  }
  std::vector<std::string> args = launch.launcher;
  args.insert(args.end(), {"-np", std::to_string(launch.workers + 1), launch.worker_path});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  // Its own process group (to stop it whole), no signal blocked (kurmetd blocks SIGINT and
  // SIGTERM for its signal thread), SIGPIPE at its default.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, pipe;
  sigemptyset(&none);
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &pipe);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawnp(&pid_, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(in[0]);
  ::close(out[1]);
  to_relay_ = in[1];
  from_relay_ = out[0];
  if (rc != 0) {
    pid_ = -1;
    Stop();
    throw std::runtime_error("MPI: cannot start " + args[0] + ": " + std::strerror(rc));
  }
}

MpiEvaluator::~MpiEvaluator() {
  Stop();
}

void MpiEvaluator::Stop() {
  if (to_relay_ >= 0) ::close(to_relay_);  // the relay stops the workers and ends
  to_relay_ = -1;
  if (from_relay_ >= 0) ::close(from_relay_);
  from_relay_ = -1;
  if (pid_ <= 0) return;
  if (!WaitExit(pid_, exit_grace_)) {
    ::kill(-pid_, SIGTERM);
    if (!WaitExit(pid_, exit_grace_)) {
      ::kill(-pid_, SIGKILL);
      WaitExit(pid_, exit_grace_);
    }
  }
  pid_ = -1;
}

void MpiEvaluator::Evaluate(const std::vector<EvaluationRecord*>& records,
                            const std::function<void(EvaluationRecord&)>& finished,
                            const std::function<bool()>& cancelled) {
  if (pid_ <= 0) throw std::runtime_error("MPI: the workers were stopped");
  std::map<int, EvaluationRecord*> waiting;
  for (EvaluationRecord* r : records) waiting[r->index] = r;
  // Requests from a thread of their own: a large batch must not fill the pipe to the relay
  // while the relay waits for its results to be read.
  std::string write_error;
  const bool send_spec = !spec_sent_;
  spec_sent_ = true;
  const int to_relay = to_relay_;
  std::thread writer([&, to_relay] {
    try {
      if (send_spec) wire::WriteFrame(to_relay, spec_);
      for (const EvaluationRecord* r : records) wire::WriteFrame(to_relay, wire::EncodeRequest(*r));
    } catch (const std::exception& e) {
      write_error = e.what();
    } catch (...) {
      write_error = "an unknown error";
    }
  });
  std::exception_ptr failure;
  try {
    std::string frame;
    while (!waiting.empty()) {
      pollfd p{from_relay_, POLLIN, 0};
      const int ready = ::poll(&p, 1, kCancelLookMs);
      if (ready < 0 && errno != EINTR) {
        throw std::runtime_error(std::string("MPI: poll: ") + std::strerror(errno));
      }
      if (ready <= 0) {
        if (cancelled && cancelled()) throw StopRequest{"cancelled"};
        continue;
      }
      if (!wire::ReadFrame(from_relay_, frame)) {
        throw std::runtime_error("MPI: the workers ended with " + std::to_string(waiting.size()) +
                                 " evaluations unanswered (see the server's log)");
      }
      EvaluationRecord result = wire::DecodeResult(frame);
      const auto it = waiting.find(result.index);
      if (it == waiting.end()) {
        throw std::runtime_error("MPI: an answer for evaluation " + std::to_string(result.index) +
                                 ", which was not asked for");
      }
      EvaluationRecord& r = *it->second;
      r.evaluation = std::move(result.evaluation);
      r.duration_s = result.duration_s;
      waiting.erase(it);
      finished(r);
    }
  } catch (...) {
    failure = std::current_exception();
  }
  // On a failure the writer may be blocked on a relay that no longer reads: stopping the
  // MPI job (its process group) makes its writes fail, and it returns.
  if (failure) {
    ::kill(-pid_, SIGTERM);
  }
  writer.join();
  if (failure) {
    Stop();
    std::rethrow_exception(failure);
  }
  if (!write_error.empty()) {
    Stop();
    throw std::runtime_error("MPI: " + write_error);
  }
}

}  // namespace kurmet::tuner
