// The MPI evaluator on loopback (`mpirun --allow-run-as-root --oversubscribe -np 3`: a
// relay and 2 workers): a jump tuning search by pso_gen whose generations are evaluated by
// the OpenMPI workers gives the same result, bit for bit, as the same search on the
// thread pool; and an MPI job that cannot start is an error, not a hang.
#include "tuner/mpi_evaluator.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "tuner/job_problem.hpp"
#include "tuner/run_book.hpp"

namespace kurmet::tuner {
namespace {

JobSpec PsoSpec() {
  JobSpec spec;
  spec.kind = "jump";
  spec.optimiser.algorithm = "pso_gen";
  spec.optimiser.max_evaluations = 32;  // 4 batches of 8
  spec.optimiser.seed = 9;
  spec.optimiser.workers = 2;
  spec.optimiser.population = 8;
  return spec;
}

MpiLaunch Loopback() {
  MpiLaunch launch;
  launch.launcher = {"mpirun", "--allow-run-as-root", "--oversubscribe"};
  launch.worker_path = KURMET_WORKER_PATH;
  launch.workers = 2;
  return launch;
}

TEST(MpiEvaluator, ASearchOnMpiWorkersEqualsTheThreadPoolsBitForBit) {
  const JobSpec spec = PsoSpec();
  const JobEnvironment environment;
  const JobProblem problem = MakeJobProblem(spec, environment);
  const OptimiseResult threads = Optimise(*problem.problem, spec.optimiser);

  MpiEvaluator mpi(Loopback(), spec, environment);
  OptimiseHooks hooks;
  int done = 0;
  hooks.batch_evaluator = [&](const std::vector<EvaluationRecord*>& batch,
                              const std::function<void(EvaluationRecord&)>& finished) {
    mpi.Evaluate(batch, [&](EvaluationRecord& r) {
      ++done;
      finished(r);
    });
  };
  const OptimiseResult on_mpi = Optimise(*problem.problem, spec.optimiser, hooks);
  EXPECT_EQ(done, 32);
  ASSERT_EQ(on_mpi.history.size(), threads.history.size());
  for (std::size_t i = 0; i < threads.history.size(); ++i) {
    const Evaluation &a = threads.history[i].evaluation, &b = on_mpi.history[i].evaluation;
    ASSERT_EQ(threads.history[i].x, on_mpi.history[i].x) << "evaluation " << i + 1;
    ASSERT_EQ(a.ok, b.ok);
    ASSERT_EQ(a.objective, b.objective) << "evaluation " << i + 1;
    ASSERT_EQ(a.constraints, b.constraints);
    ASSERT_EQ(a.metrics, b.metrics);
  }
  EXPECT_EQ(on_mpi.best.index, threads.best.index);
  // The jumps were really made: Table 5.1 region heights, not zeros.
  EXPECT_GT(-on_mpi.best.evaluation.objective, 0.4);
}

TEST(MpiEvaluator, AWorkerProgramThatIsNotThereIsAnErrorNotAHang) {
  MpiLaunch launch = Loopback();
  launch.worker_path = "/nonexistent/kurmet-worker";
  const JobSpec spec = PsoSpec();
  MpiEvaluator mpi(launch, spec, JobEnvironment{});
  EvaluationRecord r;
  r.index = 1;
  r.x = MakeJobProblem(spec, JobEnvironment{}).problem->start();
  std::vector<EvaluationRecord*> batch = {&r};
  EXPECT_THROW(mpi.Evaluate(batch, [](EvaluationRecord&) {}), std::runtime_error);
}

TEST(MpiEvaluator, ACancelEndsTheWaitForALauncherThatHangsAndTheLauncherIsStopped) {
  MpiLaunch launch = Loopback();
  // A launcher that never starts the job (a dead host, a queue that never grants).
  launch.launcher = {"sh", "-c", "exec sleep 60", "sh"};
  launch.exit_grace_s = 0.5;
  const JobSpec spec = PsoSpec();
  const auto start = std::chrono::steady_clock::now();
  {
    MpiEvaluator mpi(launch, spec, JobEnvironment{});
    EvaluationRecord r;
    r.index = 1;
    r.x = MakeJobProblem(spec, JobEnvironment{}).problem->start();
    std::vector<EvaluationRecord*> batch = {&r};
    const auto cancelled = [&] {
      return std::chrono::steady_clock::now() - start > std::chrono::milliseconds(300);
    };
    try {
      mpi.Evaluate(
          batch, [](EvaluationRecord&) {}, cancelled);
      FAIL() << "returned without an answer";
    } catch (const StopRequest& stop) {
      EXPECT_EQ(stop.reason, "cancelled");
    }
  }  // the destructor closes the pipes, waits 0.5 s, then stops the process group
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

}  // namespace
}  // namespace kurmet::tuner
