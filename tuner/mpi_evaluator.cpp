#include "tuner/mpi_evaluator.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "tuner/evaluation_wire.hpp"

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

MpiEvaluator::MpiEvaluator(const MpiLaunch& launch, const JobSpec& spec,
                           const JobEnvironment& environment) {
  if (launch.workers < 1) throw std::runtime_error("MPI: at least one worker is needed");
  if (launch.launcher.empty()) throw std::runtime_error("MPI: no launcher (mpirun) given");
  // A write to a relay that died must be an error, not a signal that ends the server.
  ::signal(SIGPIPE, SIG_IGN);
  int in[2], out[2];
  if (::pipe(in) != 0 || ::pipe(out) != 0) {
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
  for (int fd : {in[0], in[1], out[0], out[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  const int rc = posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(in[0]);
  ::close(out[1]);
  to_relay_ = in[1];
  from_relay_ = out[0];
  if (rc != 0) {
    ::close(to_relay_);
    ::close(from_relay_);
    throw std::runtime_error("MPI: cannot start " + args[0] + ": " + std::strerror(rc));
  }
  wire::WriteFrame(to_relay_, WorkerSpec(spec, environment));
}

MpiEvaluator::~MpiEvaluator() {
  if (to_relay_ >= 0) ::close(to_relay_);  // the relay stops the workers and ends
  if (from_relay_ >= 0) ::close(from_relay_);
  if (pid_ > 0) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void MpiEvaluator::Evaluate(const std::vector<EvaluationRecord*>& records,
                            const std::function<void(EvaluationRecord&)>& finished) {
  std::map<int, EvaluationRecord*> waiting;
  for (EvaluationRecord* r : records) waiting[r->index] = r;
  // Requests from a thread of their own: a large batch must not fill the pipe to the relay
  // while the relay waits for its results to be read.
  std::string write_error;
  std::thread writer([&] {
    try {
      for (const EvaluationRecord* r : records)
        wire::WriteFrame(to_relay_, wire::EncodeRequest(*r));
    } catch (const std::exception& e) {
      write_error = e.what();
    }
  });
  std::string failure;
  try {
    std::string frame;
    while (!waiting.empty()) {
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
  } catch (const std::exception& e) {
    failure = e.what();
  }
  writer.join();  // a relay that died makes its writes fail (EPIPE): it returns
  if (!failure.empty()) throw std::runtime_error(failure);
  if (!write_error.empty()) throw std::runtime_error("MPI: " + write_error);
}

}  // namespace kurmet::tuner
