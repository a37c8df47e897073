// Micro-benchmarks of the plant's building blocks (Google Benchmark): one force evaluation,
// one full right-hand side, one root-function evaluation and one control tick, in flight
// and in stance. The whole-scenario real-time factors are `kurmet-sim bench`.
#include <benchmark/benchmark.h>

#include "plant/held_pose.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_simulator.hpp"

namespace {

using namespace kurmet::plant;

struct Fixture {
  std::shared_ptr<const PlantModel> model =
      std::make_shared<const PlantModel>(LoadPlantModel(DefaultPlantConfigPath()));
  HeldPose pose = MakeHeldPose(*model, StartPose{0.60, -0.1745, 0.1745});
};

// A simulator in stance: 200 ms into the nominal drop, both feet on the ground.
struct StanceFixture : Fixture {
  PlantSimulator sim{model, NamedIntegrator("default"), pose.state, InitialHybridState(*model)};
  StanceFixture() {
    for (int k = 0; k < 200; ++k) sim.Tick(pose.motor_setpoints_rad);
  }
};

void BM_DerivativesStance(benchmark::State& state) {
  StanceFixture f;
  const PlantSimulator& sim = f.sim;
  PlantEvaluation eval;
  StateVector ydot;
  const StateVector y = sim.state();
  for (auto _ : state) {
    CalcDerivatives(*f.model, sim.hybrid(), sim.input(), y, eval, ydot);
    benchmark::DoNotOptimize(ydot);
  }
}
BENCHMARK(BM_DerivativesStance);

void BM_ForcesStance(benchmark::State& state) {
  StanceFixture f;
  const PlantSimulator& sim = f.sim;
  PlantEvaluation eval;
  const StateVector y = sim.state();
  for (auto _ : state) {
    CalcForces(*f.model, sim.hybrid(), sim.input(), y, eval);
    benchmark::DoNotOptimize(eval.generalized_force);
  }
}
BENCHMARK(BM_ForcesStance);

void BM_KinematicsOnly(benchmark::State& state) {
  Fixture f;
  Kinematics kin;
  for (auto _ : state) {
    CalcKinematics(*f.model, f.pose.state, kin);
    benchmark::DoNotOptimize(kin.p_W_point[0]);
  }
}
BENCHMARK(BM_KinematicsOnly);

void BM_TickFlight(benchmark::State& state) {
  Fixture f;
  PlantSimulator sim(f.model, NamedIntegrator("default"), f.pose.state,
                     InitialHybridState(*f.model));
  for (auto _ : state) {
    if (sim.time_s() > 0.1) {
      state.PauseTiming();
      sim.~PlantSimulator();
      new (&sim) PlantSimulator(f.model, NamedIntegrator("default"), f.pose.state,
                                InitialHybridState(*f.model));
      state.ResumeTiming();
    }
    sim.Tick(f.pose.motor_setpoints_rad);
  }
}
BENCHMARK(BM_TickFlight);

}  // namespace

BENCHMARK_MAIN();

namespace {
void BM_MassMatrixAndBias(benchmark::State& state) {
  Fixture f;
  Kinematics kin;
  CalcKinematics(*f.model, f.pose.state, kin);
  std::array<Vector6d, kNumJoints> ext;
  for (auto& e : ext) e.setZero();
  for (auto _ : state) {
    std::array<SpatialInertia, kNumJoints> inertia;
    CalcBodyInertias(*f.model, kin, inertia);
    Matrix6d M;
    CalcMassMatrix(*f.model, kin, inertia, M);
    Vector6d h = CalcBiasForces(*f.model, kin, inertia, f.pose.state, ext);
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(h);
  }
}
BENCHMARK(BM_MassMatrixAndBias);

void BM_BodyInertias(benchmark::State& state) {
  Fixture f;
  Kinematics kin;
  CalcKinematics(*f.model, f.pose.state, kin);
  for (auto _ : state) {
    std::array<SpatialInertia, kNumJoints> inertia;
    CalcBodyInertias(*f.model, kin, inertia);
    benchmark::DoNotOptimize(inertia);
  }
}
BENCHMARK(BM_BodyInertias);

void BM_SolveMassMatrix(benchmark::State& state) {
  Fixture f;
  Kinematics kin;
  CalcKinematics(*f.model, f.pose.state, kin);
  std::array<SpatialInertia, kNumJoints> inertia;
  CalcBodyInertias(*f.model, kin, inertia);
  Matrix6d M;
  CalcMassMatrix(*f.model, kin, inertia, M);
  Vector6d b = Vector6d::Ones();
  for (auto _ : state) {
    Vector6d x = SolveMassMatrix(M, b);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_SolveMassMatrix);
}  // namespace
