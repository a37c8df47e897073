// kurmet-tuner-bench: how fast the tuner evaluates jump tuning, printed as Markdown
// (docs/PERFORMANCE.md §2b), and the jump's trade-offs (docs/CONTROL.md §5).
//
//   kurmet-tuner-bench [--section throughput|search|pareto] [--rounds N] [--batch N]
//                      [--evaluations N] [--out-dir DIR]
//
// throughput: one batch of jump evaluations (points spread over the bounds by a fixed
//   generator) on 1 thread, the baseline, then on 2 threads, on every core, and on 2
//   OpenMPI workers (mpirun --allow-run-as-root --oversubscribe -np 3 kurmet-worker, started
//   once before the rounds), in alternating rounds; evaluations per second and their ratio
//   to the baseline of the same round, and whether every result equals the baseline's to
//   the bit.
// search: a pso_gen job's search from Table 5.1 on 2 threads (the Optimise call a job
//   makes): wall time to the first safe jump of 0.80 m and to the end, the best safe jump.
// pareto: an nsga2 search of the same problem on 2 threads (population 48, --evaluations,
//   default 36000, seed 1) over the primary TOF (the objective), the peak PD current
//   (minimised) and the smallest joint margin (maximised); its Pareto front of safe jumps
//   as DIR/jump-pareto-front.csv and DIR/jump-pareto-front.png (TOF against peak current,
//   coloured by margin, over the other safe evaluations; gnuplot), and the trade-offs it
//   shows. Not in the default sections (about 2.5 minutes).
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

#include "clients/common/plot.hpp"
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

// A jump's line of the front's table: its TOF, current and margin.
std::string JumpLine(const tuner::EvaluationRecord& r) {
  char line[160];
  std::snprintf(line, sizeof line, "%.3f m, %.0f A, margin %.3f rad (evaluation %d)",
                tuner::MetricValue(r.evaluation, "primary_height_m"),
                tuner::MetricValue(r.evaluation, "peak_current_a"),
                tuner::MetricValue(r.evaluation, "smallest_joint_margin_rad"), r.index);
  return line;
}

// "height current margin" rows for gnuplot.
std::string PlotRow(const tuner::Evaluation& e) {
  char row[96];
  std::snprintf(row, sizeof row, "%.6f %.3f %.6f\n", tuner::MetricValue(e, "primary_height_m"),
                tuner::MetricValue(e, "peak_current_a"),
                tuner::MetricValue(e, "smallest_joint_margin_rad"));
  return row;
}

void Pareto(int evaluations, const std::filesystem::path& out_dir) {
  const auto problem_ptr = NominalJumpProblem();
  const tuner::Problem& problem = *problem_ptr;
  tuner::OptimiserSettings s;
  s.algorithm = "nsga2";
  s.extra_objectives = {"peak_current_a", "-smallest_joint_margin_rad"};
  s.population = 48;
  s.max_evaluations = evaluations;
  s.workers = 2;
  s.seed = 1;
  const auto start = Clock::now();
  const tuner::OptimiseResult r = tuner::Optimise(problem, s);
  const double total = Seconds(start);
  const tuner::Evaluation baseline = problem.Evaluate(problem.start(), 0);
  const auto record = [&](int index) -> const tuner::EvaluationRecord& {
    return r.history.at(static_cast<std::size_t>(index - 1));
  };
  int safe = 0;
  std::string safe_rows;
  for (const tuner::EvaluationRecord& h : r.history) {
    if (!h.evaluation.ok || tuner::Violation(h.evaluation) > 0.0) continue;
    ++safe;
    safe_rows += PlotRow(h.evaluation);
  }

  // The front as CSV: its metrics, then its parameters.
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path csv_path = out_dir / "jump-pareto-front.csv";
  std::string csv =
      "index,primary_height_m,peak_current_a,smallest_joint_margin_rad,recovery_tof_height_m";
  for (const std::string& name : problem.parameter_names()) csv += "," + name;
  csv += "\n";
  std::string front_rows;
  for (const int index : r.pareto_front) {
    const tuner::EvaluationRecord& m = record(index);
    char line[160];
    std::snprintf(line, sizeof line, "%d,%.6f,%.3f,%.6f,%.6f", index,
                  tuner::MetricValue(m.evaluation, "primary_height_m"),
                  tuner::MetricValue(m.evaluation, "peak_current_a"),
                  tuner::MetricValue(m.evaluation, "smallest_joint_margin_rad"),
                  tuner::MetricValue(m.evaluation, "recovery_tof_height_m"));
    csv += line;
    for (const double x : m.x) {
      std::snprintf(line, sizeof line, ",%.17g", x);
      csv += line;
    }
    csv += "\n";
    front_rows += PlotRow(m.evaluation);
  }
  if (FILE* f = std::fopen(csv_path.c_str(), "wb")) {
    std::fwrite(csv.data(), 1, csv.size(), f);
    std::fclose(f);
  } else {
    std::fprintf(stderr, "kurmet-tuner-bench: cannot write %s\n", csv_path.c_str());
  }

  // The figure: TOF against current, the front coloured by margin over the other safe jumps.
  clients::GnuplotPlot plot;
  plot.width_px = 1400;
  plot.height_px = 1000;
  plot.data = {
      {"front.dat", front_rows}, {"safe.dat", safe_rows}, {"table.dat", PlotRow(baseline)}};
  char title[200];
  std::snprintf(title, sizeof title,
                "Jump tuning, nsga2: the Pareto front of %zu safe jumps (%d evaluations, "
                "population %d, seed %llu)",
                r.pareto_front.size(), r.evaluations, s.population,
                static_cast<unsigned long long>(s.seed));
  plot.script = std::string("set title ") + clients::GnuplotQuoted(title) +
                " noenhanced\n"
                "set xlabel 'peak PD current asked for, both jumps (A)'\n"
                "set ylabel 'primary jump TOF height (m)'\n"
                "set cblabel 'smallest hip / knee margin to a limit, both jumps (rad)'\n"
                "set palette defined (0 '#b2182b', 0.5 '#f4a582', 1 '#2166ac')\n"
                "set grid\nset key bottom right box opaque\n"
                "set xrange [0:*]\nset offsets 0, 0, graph 0.04, graph 0.02\n"
                "plot 'safe.dat' using 2:1 with points pt 7 ps 0.35 lc rgb '#bbbbbb' "
                "title 'other safe evaluations', \\\n"
                "     'front.dat' using 2:1:3 with points pt 7 ps 1.3 lc palette "
                "title 'Pareto front (safe)', \\\n"
                "     'table.dat' using 2:1 with points pt 6 ps 2.5 lw 2 lc rgb 'black' "
                "title 'Table 5.1 (unsafe: knee in its stop)'\n";
  const std::filesystem::path png_path = out_dir / "jump-pareto-front.png";
  std::string plot_note = png_path.string();
  try {
    clients::PlotPng(plot, png_path);
  } catch (const clients::PlotError& e) {
    plot_note = std::string("not drawn: ") + e.what();
  }

  // The trade-offs, from the front (whatever is least in current above a height, or most
  // in margin, is on it or tied with a member).
  const auto least_current_above = [&](double height_m) -> std::string {
    const tuner::EvaluationRecord* found = nullptr;
    for (const int index : r.pareto_front) {
      const tuner::EvaluationRecord& m = record(index);
      if (tuner::MetricValue(m.evaluation, "primary_height_m") < height_m) continue;
      if (!found || tuner::MetricValue(m.evaluation, "peak_current_a") <
                        tuner::MetricValue(found->evaluation, "peak_current_a"))
        found = &m;
    }
    return found ? JumpLine(*found) : "none";
  };
  const auto most_margin_above = [&](double height_m) -> std::string {
    const tuner::EvaluationRecord* found = nullptr;
    for (const int index : r.pareto_front) {
      const tuner::EvaluationRecord& m = record(index);
      if (tuner::MetricValue(m.evaluation, "primary_height_m") < height_m) continue;
      if (!found || tuner::MetricValue(m.evaluation, "smallest_joint_margin_rad") >
                        tuner::MetricValue(found->evaluation, "smallest_joint_margin_rad"))
        found = &m;
    }
    return found ? JumpLine(*found) : "none";
  };
  std::printf(
      "Jump tuning trade-offs: nsga2, %d evaluations (population %d), seed %llu, 2 threads; "
      "objectives: primary TOF (max), peak PD current (min), smallest joint margin (max)\n\n",
      r.evaluations, s.population, static_cast<unsigned long long>(s.seed));
  std::printf("| what | value |\n|---|---|\n");
  std::printf("| Table 5.1 evaluated the same way | %.3f m, %.0f A, margin %.3f rad (%s) |\n",
              tuner::MetricValue(baseline, "primary_height_m"),
              tuner::MetricValue(baseline, "peak_current_a"),
              tuner::MetricValue(baseline, "smallest_joint_margin_rad"),
              tuner::Violation(baseline) <= 0.0 ? "safe" : "unsafe");
  std::printf("| safe evaluations | %d of %d |\n", safe, r.evaluations);
  std::printf("| Pareto front | %zu safe jumps |\n", r.pareto_front.size());
  std::printf("| the highest safe jump (the best) | %s |\n",
              r.feasible ? JumpLine(r.best).c_str() : "none");
  for (const double h : {0.70, 0.75, 0.80, 0.85}) {
    std::printf("| the least current of a safe jump of %.2f m or more | %s |\n", h,
                least_current_above(h).c_str());
  }
  std::printf("| the least current of any safe jump | %s |\n", least_current_above(0).c_str());
  for (const double h : {0.75, 0.80}) {
    std::printf("| the largest margin of a safe jump of %.2f m or more | %s |\n", h,
                most_margin_above(h).c_str());
  }
  std::printf("| the front | %s |\n| the plot | %s |\n", csv_path.c_str(), plot_note.c_str());
  std::printf("| wall time of the search | %.1f s (%.1f evaluations / s) |\n", total,
              r.evaluations / total);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections;
  int rounds = 3, batch = 48, evaluations = 36000;
  std::filesystem::path out_dir = ".";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--section" && i + 1 < argc) {
      sections.emplace_back(argv[++i]);
    } else if (a == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--batch" && i + 1 < argc) {
      batch = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--evaluations" && i + 1 < argc) {
      evaluations = std::max(48, std::atoi(argv[++i]));
    } else if (a == "--out-dir" && i + 1 < argc) {
      out_dir = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-tuner-bench [--section throughput|search|pareto]... "
                   "[--rounds N] [--batch N] [--evaluations N] [--out-dir DIR]\n");
      return 2;
    }
  }
  if (sections.empty()) sections = {"throughput", "search"};
  for (const std::string& s : sections) {
    if (s == "throughput") {
      Throughput(rounds, batch);
    } else if (s == "search") {
      Search();
    } else if (s == "pareto") {
      Pareto(evaluations, out_dir);
    } else {
      std::fprintf(stderr, "kurmet-tuner-bench: unknown section '%s'\n", s.c_str());
      return 2;
    }
    std::printf("\n");
  }
  return 0;
}
