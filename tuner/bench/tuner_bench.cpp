// kurmet-tuner-bench: how fast the tuner evaluates jump tuning, printed as Markdown
// (docs/PERFORMANCE.md §2b).
//
//   kurmet-tuner-bench [--section throughput|search] [--rounds N] [--batch N]
//
// throughput: one batch of jump evaluations (points spread over the bounds by a fixed
//   generator) on 1 thread, the baseline, then on 2 threads, on every core, and on 2
//   OpenMPI workers (mpirun --allow-run-as-root --oversubscribe -np 3 kurmet-worker, started
//   once before the rounds), in alternating rounds; evaluations per second and their ratio
//   to the baseline of the same round, and whether every result equals the baseline's to
//   the bit.
// search: a pso_gen job's search from Table 5.1 on 2 threads (the Optimise call a job
//   makes): wall time to the first safe jump of 0.80 m and to the end, the best safe jump.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <filesystem>

#include "tuner/batch_evaluator.hpp"
#include "tuner/job_problem.hpp"
#include "tuner/mpi_evaluator.hpp"
#include "tuner/optimiser.hpp"

namespace {

using namespace kurmet;
using Clock = std::chrono::steady_clock;

// The jump tuning problem a job of the default spec gets: Table 5.1 on the nominal plant.
std::shared_ptr<const tuner::Problem> NominalJumpProblem() {
  tuner::JobSpec spec;
  spec.kind = "jump";
  return tuner::MakeJobProblem(spec, tuner::JobEnvironment{}).problem;
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool SameBits(const tuner::Evaluation& a, const tuner::Evaluation& b) {
  return a.ok == b.ok && std::memcmp(&a.objective, &b.objective, sizeof(double)) == 0 &&
         a.constraints == b.constraints;
}

void Throughput(int rounds, int batch_size) {
  const auto problem_ptr = NominalJumpProblem();
  const tuner::Problem& problem = *problem_ptr;
  const std::vector<double> lo = problem.lower(), hi = problem.upper();
  std::mt19937_64 generator(20261220);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> points(static_cast<std::size_t>(batch_size));
  for (auto& x : points) {
    for (std::size_t i = 0; i < lo.size(); ++i)
      x.push_back(lo[i] + unit(generator) * (hi[i] - lo[i]));
  }
  const int cores = tuner::ResolveWorkers(0);
  std::vector<int> worker_counts = {1, 2};
  if (cores > 2) worker_counts.push_back(cores);
  // The MPI workers evaluate the same problem, rebuilt from a jump job's spec.
  tuner::JobSpec spec;
  spec.kind = "jump";
  tuner::MpiLaunch launch;
  launch.launcher = {"mpirun", "--allow-run-as-root", "--oversubscribe"};
  launch.worker_path =
      (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "kurmet-worker").string();
  launch.workers = 2;
  const auto mpi_start = Clock::now();
  tuner::MpiEvaluator mpi(launch, spec, tuner::JobEnvironment{});
  std::vector<tuner::EvaluationRecord> warm(1);
  warm[0].index = 1;
  warm[0].x = points[0];
  mpi.Evaluate({&warm[0]}, [](tuner::EvaluationRecord&) {});
  std::printf("(the MPI job took %.2f s to start and answer its first evaluation)\n\n",
              Seconds(mpi_start));
  std::printf(
      "Jump tuning throughput: a batch of %d evaluations (points spread over the bounds), "
      "%d rounds, %d cores\n\n",
      batch_size, rounds, cores);
  std::printf(
      "| round | threads | wall (s) | evaluations / s | ratio to 1 thread | results as 1 "
      "thread's |\n|---|---|---|---|---|---|\n");
  for (int round = 1; round <= rounds; ++round) {
    std::vector<tuner::Evaluation> baseline;
    double baseline_rate = 0;
    for (int workers : worker_counts) {
      std::vector<tuner::Evaluation> results(points.size());
      const auto start = Clock::now();
      tuner::ParallelFor(batch_size, workers, [&](int i) {
        results[static_cast<std::size_t>(i)] =
            problem.Evaluate(points[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i));
      });
      const double wall = Seconds(start);
      const double rate = batch_size / wall;
      bool same = true;
      if (workers == 1) {
        baseline = results;
        baseline_rate = rate;
      } else {
        for (std::size_t i = 0; i < results.size(); ++i)
          same = same && SameBits(results[i], baseline[i]);
      }
      std::printf("| %d | %d | %.2f | %.1f | %.2f | %s |\n", round, workers, wall, rate,
                  rate / baseline_rate,
                  workers == 1 ? "(baseline)"
                  : same       ? "identical"
                               : "DIFFERENT");
    }
    std::vector<tuner::EvaluationRecord> records(points.size());
    std::vector<tuner::EvaluationRecord*> batch;
    for (std::size_t i = 0; i < points.size(); ++i) {
      records[i].index = static_cast<int>(i);
      records[i].seed = i;
      records[i].x = points[i];
      batch.push_back(&records[i]);
    }
    const auto start = Clock::now();
    mpi.Evaluate(batch, [](tuner::EvaluationRecord&) {});
    const double wall = Seconds(start);
    bool same = true;
    for (std::size_t i = 0; i < records.size(); ++i) {
      same = same && SameBits(records[i].evaluation, baseline[i]);
    }
    std::printf("| %d | 2 MPI workers | %.2f | %.1f | %.2f | %s |\n", round, wall,
                batch_size / wall, batch_size / wall / baseline_rate,
                same ? "identical" : "DIFFERENT");
  }
}

void Search() {
  const auto problem_ptr = NominalJumpProblem();
  const tuner::Problem& problem = *problem_ptr;
  tuner::OptimiserSettings s;
  s.algorithm = "pso_gen";
  s.max_evaluations = 12000;
  s.workers = 2;
  s.seed = 2;
  const auto start = Clock::now();
  double first_safe_080_s = NAN;
  int first_safe_080_index = 0;
  const tuner::OptimiseResult r = tuner::Optimise(
      problem, s, [&](const tuner::EvaluationRecord& latest, const tuner::EvaluationRecord&) {
        if (std::isnan(first_safe_080_s) && latest.evaluation.ok &&
            tuner::Violation(latest.evaluation) <= 0.0 && -latest.evaluation.objective >= 0.80) {
          first_safe_080_s = Seconds(start);
          first_safe_080_index = latest.index;
        }
      });
  const double total = Seconds(start);
  const tuner::Evaluation baseline = problem.Evaluate(problem.start(), 0);
  std::printf("Jump tuning search: pso_gen, %d evaluations, seed %llu, 2 threads\n\n",
              r.evaluations, static_cast<unsigned long long>(s.seed));
  std::printf("| what | value |\n|---|---|\n");
  std::printf("| Table 5.1 evaluated the same way | %.4f m (%s) |\n", -baseline.objective,
              tuner::Violation(baseline) <= 0.0 ? "safe" : "unsafe");
  std::printf("| first safe jump of at least 0.80 m | evaluation %d, after %.1f s |\n",
              first_safe_080_index, first_safe_080_s);
  std::printf("| best safe jump | %.4f m (evaluation %d), %s |\n", -r.best.evaluation.objective,
              r.best.index, r.feasible ? "safe" : "NOT safe");
  std::printf("| best against Table 5.1 | %+.1f %% |\n",
              100.0 * (-r.best.evaluation.objective / -baseline.objective - 1.0));
  std::printf("| wall time of the search | %.1f s (%.1f evaluations / s) |\n", total,
              r.evaluations / total);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections;
  int rounds = 3, batch = 48;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--section" && i + 1 < argc) {
      sections.emplace_back(argv[++i]);
    } else if (a == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--batch" && i + 1 < argc) {
      batch = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-tuner-bench [--section throughput|search]... [--rounds N] "
                   "[--batch N]\n");
      return 2;
    }
  }
  if (sections.empty()) sections = {"throughput", "search"};
  for (const std::string& s : sections) {
    if (s == "throughput") {
      Throughput(rounds, batch);
    } else if (s == "search") {
      Search();
    } else {
      std::fprintf(stderr, "kurmet-tuner-bench: unknown section '%s'\n", s.c_str());
      return 2;
    }
    std::printf("\n");
  }
  return 0;
}
