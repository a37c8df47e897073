// kurmet-worker: the OpenMPI side of the tuner's MPI evaluator (tuner/mpi_evaluator.hpp),
// started by the server as `mpirun ... -np N+1 kurmet-worker`.
//
// Rank 0 relays: it reads the job's spec and then requests from stdin, hands each request
// to an idle rank, and writes each result to stdout as it comes back (frames of
// tuner/evaluation_wire.hpp). Ranks 1..N rebuild the job's problem from the spec and
// evaluate what they are sent. When stdin closes (the server is done with the job, or
// died) rank 0 waits for the evaluations in flight, stops the others, and all exit.
#include <mpi.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <deque>
#include <string>
#include <vector>

#include "tuner/evaluation_deadline.hpp"
#include "tuner/evaluation_wire.hpp"
#include "tuner/job_problem.hpp"
#include "tuner/mpi_evaluator.hpp"

#if defined(__SANITIZE_ADDRESS__)
// OpenMPI does not free what its components allocate (libmpi, its dlopen'ed plugins, some
// before main); LeakSanitizer would report that at every exit of this program. The problem
// it evaluates is leak-checked where the tests run it in process.
extern "C" int __lsan_is_turned_off() {
  return 1;
}
#endif

namespace {

using namespace kurmet::tuner;

constexpr int kTagRequest = 1;
constexpr int kTagResult = 2;
constexpr int kTagStop = 3;
// How long an idle rank sleeps between looks for work: OpenMPI's blocking calls spin, which
// on a shared machine takes the cores the busy ranks (and the server) need.
constexpr long kIdleSleepNs = 200'000;

void IdleSleep() {
  const timespec t{0, kIdleSleepNs};
  ::nanosleep(&t, nullptr);
}

// Waits, sleeping between looks, for a message from `from` with `tag`.
MPI_Status WaitFor(int from, int tag) {
  int ready = 0;
  MPI_Status status;
  for (;;) {
    MPI_Iprobe(from, tag, MPI_COMM_WORLD, &ready, &status);
    if (ready) return status;
    IdleSleep();
  }
}

void SendBytes(const std::string& bytes, int to, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

std::string ReceiveBytes(int from, int tag, MPI_Status& status) {
  status = WaitFor(from, tag);
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

void Broadcast(std::string& bytes) {
  int size = static_cast<int>(bytes.size());
  MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(size));
  MPI_Bcast(bytes.data(), size, MPI_BYTE, 0, MPI_COMM_WORLD);
}

int Relay(int ranks) {
  std::string spec;
  if (!wire::ReadFrame(STDIN_FILENO, spec)) spec.clear();
  Broadcast(spec);
  if (spec.empty()) return 1;
  std::vector<int> idle;
  for (int r = ranks - 1; r >= 1; --r) idle.push_back(r);
  std::deque<std::string> pending;
  int in_flight = 0;
  bool input_open = true;
  while (input_open || in_flight > 0 || !pending.empty()) {
    while (!idle.empty() && !pending.empty()) {
      SendBytes(pending.front(), idle.back(), kTagRequest);
      pending.pop_front();
      idle.pop_back();
      ++in_flight;
    }
    int ready = 0;
    if (in_flight > 0) {
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &ready, MPI_STATUS_IGNORE);
    }
    if (ready) {
      MPI_Status status;
      const std::string result = ReceiveBytes(MPI_ANY_SOURCE, kTagResult, status);
      wire::WriteFrame(STDOUT_FILENO, result);
      idle.push_back(status.MPI_SOURCE);
      --in_flight;
      continue;
    }
    if (input_open) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      const timespec pause{0, kIdleSleepNs};
      if (::ppoll(&p, 1, in_flight > 0 ? &pause : nullptr, nullptr) > 0) {
        std::string request;
        if (wire::ReadFrame(STDIN_FILENO, request)) {
          pending.push_back(std::move(request));
        } else {
          input_open = false;
        }
      }
    } else if (in_flight > 0) {
      IdleSleep();
    }
  }
  for (int r = 1; r < ranks; ++r) SendBytes("", r, kTagStop);
  return 0;
}

int Work() {
  // Only the relay's stdout carries frames: anything an evaluating rank prints goes to
  // stderr.
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  std::string text;
  Broadcast(text);
  if (text.empty()) return 1;
  JobSpec spec;
  JobEnvironment environment;
  ParseWorkerSpec(text, spec, environment);
  const JobProblem problem = MakeJobProblem(spec, environment);
  for (;;) {
    MPI_Status status;
    const std::string bytes = ReceiveBytes(0, MPI_ANY_TAG, status);
    if (status.MPI_TAG == kTagStop) return 0;
    EvaluationRecord r = wire::DecodeRequest(bytes);
    EvaluateWithin(*problem.problem, spec.optimiser.evaluation_timeout_s, r);
    SendBytes(wire::EncodeResult(r), 0, kTagResult);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::printf(
        "kurmet-worker: the OpenMPI workers of a kurmet tuner job, started by kurmetd as\n"
        "  LAUNCHER -np N+1 kurmet-worker   (kurmetd --mpi-launcher, default mpirun)\n"
        "Rank 0 relays the job's requests from stdin to ranks 1..N and their results to\n"
        "stdout; it is not run by hand.\n");
    return 0;
  }
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = 0;
  try {
    if (ranks < 2) {
      std::fprintf(stderr, "kurmet-worker: needs at least 2 ranks (a relay and a worker)\n");
      code = 2;
    } else {
      code = rank == 0 ? Relay(ranks) : Work();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kurmet-worker rank %d: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
