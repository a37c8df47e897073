// kurmet-calibration-bench: the calibration's recovery table (docs/CONTROL.md §6), printed
// as Markdown. A synthetic drop log (Sec. 2.5.2's pose, 3 s) is made on the nominal plant with
// the nine parameters Sec. 2.5.2 calls unknown moved to known values, with one sensor
// resolution of Gaussian noise on every sensor channel; Ipopt then fits them from the nominal
// values (Tables A.7, A.10) on 2 threads. The table gives each parameter's start, truth, fit,
// error, 95 % interval and identifiability; then the identifiable ones are fitted again alone.
//
//   kurmet-calibration-bench [--seed N] [--max-evals N] [--max-stall N] [--workers N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "plant/parameter_access.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_model.hpp"
#include "tuner/calibration.hpp"

namespace {

using namespace kurmet;

struct Truth {
  const char* key;
  double factor;  // the truth is the nominal value times this
};

// Moves of 15-40 % in both directions, each parameter its own.
const std::vector<Truth> kTruth = {
    {"usea.pretension_torque_nm", 1.20},       {"usea.hardstop_stiffness_nm_rad", 0.70},
    {"usea.hardstop_damping_nm_s_rad2", 1.40}, {"ground.normal_stiffness_n_m", 1.30},
    {"ground.tangential_stiffness_n_m", 0.80}, {"ground.normal_damping_n_s_m", 0.75},
    {"ground.tangential_damping_n_s_m", 1.25}, {"ground.static_friction", 1.15},
    {"ground.kinetic_friction", 0.85},
};

struct Fit {
  tuner::OptimiseResult result;
  tuner::CalibrationReport report;
  double seconds = 0;
};

Fit RunFit(const tuner::CalibrationSettings& settings, const tuner::OptimiserSettings& o) {
  const tuner::CalibrationProblem problem(settings);
  const auto start = std::chrono::steady_clock::now();
  Fit fit;
  fit.result = tuner::Optimise(problem, o);
  fit.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fit.report = tuner::ReportCalibration(problem, fit.result);
  return fit;
}

void PrintTable(const Fit& fit, const plant::PlantParameters& truth) {
  std::printf("| parameter | start | truth | fitted | error | 95 %% interval | identifiable |\n");
  std::printf("|---|---:|---:|---:|---:|---|---|\n");
  plant::PlantParameters t = truth;
  for (const tuner::FittedParameter& f : fit.report.fitted) {
    const double true_value = *plant::FindScalarParameter(t, f.key).value;
    const double error = 100 * (f.value - true_value) / true_value;
    char interval[96];
    if (std::isnan(f.ci95_low)) {
      std::snprintf(interval, sizeof interval, "none");
    } else {
      std::snprintf(interval, sizeof interval, "[%.4g, %.4g]", f.ci95_low, f.ci95_high);
    }
    std::printf("| `%s` | %.4g | %.4g | %.4g | %+.1f %% | %s | %s |\n", f.key.c_str(), f.start,
                true_value, f.value, error, interval,
                f.identifiable ? "yes" : ("no: " + f.why).c_str());
  }
  std::printf(
      "\n%d evaluations in %.1f s (%s); residual rms %.3f resolutions, the simulation's "
      "own noise %.3f\n\n",
      fit.result.evaluations, fit.seconds, fit.result.stop_reason.c_str(), fit.report.residual_rms,
      fit.report.simulation_noise_rms);
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  tuner::OptimiserSettings o;
  o.algorithm = "ipopt";
  o.max_evaluations = 600;
  o.max_stall_evaluations = 60;
  o.workers = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else if (a == "--max-evals" && i + 1 < argc) {
      o.max_evaluations = std::stoi(argv[++i]);
    } else if (a == "--max-stall" && i + 1 < argc) {
      o.max_stall_evaluations = std::stoi(argv[++i]);
    } else if (a == "--workers" && i + 1 < argc) {
      o.workers = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-calibration-bench [--seed N] [--max-evals N] [--max-stall N] "
                   "[--workers N]\n");
      return 2;
    }
  }
  const plant::PlantParameters nominal =
      plant::LoadPlantParameters(plant::DefaultPlantConfigPath());
  plant::PlantParameters truth = nominal;
  for (const Truth& t : kTruth) *plant::FindScalarParameter(truth, t.key).value *= t.factor;
  const plant::IntegratorSettings integrator = plant::NamedIntegrator("default");
  const control::DropSpec drop;  // Sec. 2.5.2: 0.60 m, -10 deg, 10 deg, 3 s
  const std::string log = tuner::SimulateDropLog(
      std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(truth)), integrator, drop,
      1.0, seed);

  tuner::CalibrationSettings s;
  s.plant = nominal;
  s.integrator = integrator;
  s.drop = drop;
  s.log = tuner::ParseDropLog(log, "synthetic drop");
  s.fit.clear();
  for (const Truth& t : kTruth) s.fit.emplace_back(t.key);
  std::printf("## All nine parameters of Sec. 2.5.2 (seed %llu)\n\n",
              static_cast<unsigned long long>(seed));
  const Fit all = RunFit(s, o);
  PrintTable(all, truth);

  s.fit.clear();
  for (const tuner::FittedParameter& f : all.report.fitted) {
    if (f.identifiable) s.fit.push_back(f.key);
  }
  if (s.fit.empty()) return 0;
  std::printf("## The identifiable ones alone (the others at their nominal values)\n\n");
  PrintTable(RunFit(s, o), truth);
  return 0;
}
