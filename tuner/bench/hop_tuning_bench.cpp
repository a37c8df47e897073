// kurmet-hop-tuning-bench: hop tuning's figures (docs/CONTROL.md §4), printed as Markdown, on
// the nominal plant. --section sweep: the thrust sweep of one state machine (the shipped
// configs/control/hopping.yaml, or --hopping FILE), level by level. --section tune: hop
// tuning for each objective (--objective efficiency|range, both by default) from the
// shipped values, the tuned values and what they measure against the baseline's, with the
// wall time on --workers threads.
//
//   kurmet-hop-tuning-bench [--section sweep|tune]... [--objective NAME]... [--hopping FILE]
//                           [--algorithm NAME] [--max-evals N] [--workers N] [--population N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tuner/hop_tuning.hpp"
#include "tuner/optimiser.hpp"

namespace {

using namespace kurmet;

tuner::HopTuningSettings Nominal(const std::string& hopping_path) {
  tuner::HopTuningSettings s;
  s.model = std::make_shared<const plant::PlantModel>(
      plant::LoadPlantModel(plant::DefaultPlantConfigPath()));
  s.integrator = plant::NamedIntegrator("default");
  s.baseline =
      control::LoadHoppingParameters(hopping_path.empty() ? control::DefaultHoppingConfigPath()
                                                          : std::filesystem::path(hopping_path));
  return s;
}

void Sweep(const tuner::HopTuningSettings& s) {
  const tuner::HopTuningProblem problem(s);
  std::printf(
      "| comm (motor rad) | stable | mean h (m) | sd h (mm) | mean v (cm/s) | sd v (cm/s) "
      "| peak PD current (A) |\n|---|---|---|---|---|---|---|\n");
  for (const tuner::HopLevel& l : problem.Sweep(problem.start())) {
    std::printf("| %.0f | %s | %.4f | %.2f | %.1f | %.2f | %.0f |\n", l.comm_motor_rad,
                l.stable ? "yes" : ("no: " + l.why_unstable).c_str(), l.mean_height_m,
                1e3 * l.height_sd_m, 1e2 * l.mean_velocity_m_s, 1e2 * l.velocity_sd_m_s,
                l.peak_current_a);
  }
}

void PrintEvaluation(const char* label, const tuner::Evaluation& e) {
  std::printf("| %s | %s |", label, e.ok ? (tuner::Violation(e) <= 0 ? "yes" : "no") : "failed");
  for (const char* m :
       {"thrust_at_reference_motor_rad", "stable_height_low_m", "stable_height_high_m",
        "stable_height_span_m", "stable_levels", "velocity_sd_m_s"}) {
    std::printf(" %.4g |", tuner::MetricValue(e, m));
  }
  std::printf("\n");
}

void Tune(const tuner::HopTuningSettings& base, tuner::HopObjective objective,
          const tuner::OptimiserSettings& o) {
  tuner::HopTuningSettings s = base;
  s.objective = objective;
  const tuner::HopTuningProblem problem(s);
  const auto start = std::chrono::steady_clock::now();
  const tuner::OptimiseResult r = tuner::Optimise(problem, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\n**%s**, %s, %d evaluations, %.0f s on %d threads (%s)\n\n",
              tuner::HopObjectiveName(objective), o.algorithm.c_str(), r.evaluations, seconds,
              o.workers, r.stop_reason.c_str());
  std::printf(
      "| | safe | comm at 0.58 m (motor rad) | stable low (m) | stable high (m) | span (m) | "
      "stable levels | sd v at the nearest (m/s) |\n|---|---|---|---|---|---|---|---|\n");
  PrintEvaluation("shipped", problem.Evaluate(problem.start(), 1));
  PrintEvaluation("tuned", r.best.evaluation);
  std::printf("\n| parameter | shipped | tuned |\n|---|---|---|\n");
  const auto names = problem.parameter_names();
  const auto x0 = problem.start();
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::printf("| %s | %.4g | %.4g |\n", names[i].c_str(), x0[i], r.best.x[i]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sections, objectives;
  std::string hopping;
  tuner::OptimiserSettings o;
  o.algorithm = "pso_gen";
  o.max_evaluations = 480;
  o.workers = 2;
  o.population = 24;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--section" && has) {
      sections.emplace_back(argv[++i]);
    } else if (a == "--objective" && has) {
      objectives.emplace_back(argv[++i]);
    } else if (a == "--hopping" && has) {
      hopping = argv[++i];
    } else if (a == "--algorithm" && has) {
      o.algorithm = argv[++i];
    } else if (a == "--max-evals" && has) {
      o.max_evaluations = std::stoi(argv[++i]);
    } else if (a == "--workers" && has) {
      o.workers = std::stoi(argv[++i]);
    } else if (a == "--population" && has) {
      o.population = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-hop-tuning-bench [--section sweep|tune]... [--objective "
                   "efficiency|range]... [--hopping FILE] [--algorithm NAME] [--max-evals N] "
                   "[--workers N] [--population N]\n");
      return 2;
    }
  }
  if (sections.empty()) sections = {"sweep", "tune"};
  if (objectives.empty()) objectives = {"efficiency", "range"};
  const tuner::HopTuningSettings s = Nominal(hopping);
  for (const std::string& section : sections) {
    if (section == "sweep") {
      Sweep(s);
    } else if (section == "tune") {
      for (const std::string& name : objectives) {
        Tune(s, name == "range" ? tuner::HopObjective::kRange : tuner::HopObjective::kEfficiency,
             o);
      }
    } else {
      std::fprintf(stderr, "kurmet-hop-tuning-bench: unknown section '%s'\n", section.c_str());
      return 2;
    }
  }
  return 0;
}
