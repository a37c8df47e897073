// kurmet-calibration-bench: the calibration's recovery table (docs/CONTROL.md §6), printed
// as Markdown. A synthetic drop log (Sec. 2.5.2's pose, 3 s) is made on the nominal plant with
// the nine parameters Sec. 2.5.2 calls unknown moved to known values, with one sensor
// resolution of Gaussian noise on every sensor channel; Ipopt then fits all nine from the
// nominal values (Tables A.7, A.10) on 2 threads. Once per noise seed (1..--seeds): each
// parameter's error and identifiability per seed, then each fit's evaluations, time and
// residuals.
//
//   kurmet-calibration-bench [--seeds N] [--max-evals N] [--max-stall N] [--workers N]
#include <chrono>
#include <cmath>
#include <cstdio>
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

std::string Verdict(const tuner::FittedParameter& f) {
  if (f.identifiable) return "yes";
  if (f.why.rfind("no effect", 0) == 0) return "no effect";
  return "no: " + f.why;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3;
  tuner::OptimiserSettings o;
  o.algorithm = "ipopt";
  o.max_evaluations = 600;
  o.max_stall_evaluations = 60;
  o.workers = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) {
      seeds = std::stoi(argv[++i]);
    } else if (a == "--max-evals" && i + 1 < argc) {
      o.max_evaluations = std::stoi(argv[++i]);
    } else if (a == "--max-stall" && i + 1 < argc) {
      o.max_stall_evaluations = std::stoi(argv[++i]);
    } else if (a == "--workers" && i + 1 < argc) {
      o.workers = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: kurmet-calibration-bench [--seeds N] [--max-evals N] [--max-stall N] "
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

  std::vector<Fit> fits;
  for (int seed = 1; seed <= seeds; ++seed) {
    tuner::CalibrationSettings s;
    s.plant = nominal;
    s.integrator = integrator;
    s.drop = drop;
    s.log = tuner::ParseDropLog(
        tuner::SimulateDropLog(
            std::make_shared<const plant::PlantModel>(plant::BuildPlantModel(truth)), integrator,
            drop, 1.0, static_cast<std::uint64_t>(seed)),
        "synthetic drop");
    s.fit.clear();
    for (const Truth& t : kTruth) s.fit.emplace_back(t.key);
    fits.push_back(RunFit(s, o));
  }

  std::printf("| parameter | start | truth |");
  for (int seed = 1; seed <= seeds; ++seed) std::printf(" seed %d: error, identifiable |", seed);
  std::printf("\n|---|---:|---:|");
  for (int seed = 1; seed <= seeds; ++seed) std::printf("---|");
  std::printf("\n");
  for (std::size_t j = 0; j < kTruth.size(); ++j) {
    plant::PlantParameters t = truth;
    const double true_value = *plant::FindScalarParameter(t, kTruth[j].key).value;
    std::printf("| `%s` | %.4g | %.4g |", kTruth[j].key, fits[0].report.fitted[j].start,
                true_value);
    for (const Fit& fit : fits) {
      const tuner::FittedParameter& f = fit.report.fitted[j];
      std::printf(" %+.1f %%, %s |", 100 * (f.value - true_value) / true_value, Verdict(f).c_str());
    }
    std::printf("\n");
  }
  std::printf(
      "\n| seed | evaluations | wall (s) | stop | residual rms | simulation noise rms |\n"
      "|---:|---:|---:|---|---:|---:|\n");
  for (std::size_t k = 0; k < fits.size(); ++k) {
    const Fit& fit = fits[k];
    std::printf("| %zu | %d | %.1f | %s | %.3f | %.3f |\n", k + 1, fit.result.evaluations,
                fit.seconds, fit.result.stop_reason.c_str(), fit.report.residual_rms,
                fit.report.simulation_noise_rms);
  }
  return 0;
}
