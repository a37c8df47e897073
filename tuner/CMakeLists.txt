# tuner: optimisation over state-machine parameters (issue 11): the problem interface, one
# optimiser interface over NLopt (Debian libnlopt-cxx-dev) and pagmo2 (libpagmo-dev), the
# batch evaluator, jump tuning, and the jobs: their
# specs, their problems, the SQLite store (Debian libsqlite3-dev) and the manager that
# queues and runs them. The service over it is server/tuner_service.
find_package(NLopt REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(pagmo REQUIRED)
# Ipopt (Debian coinor-libipopt-dev) by its headers and libipopt alone: pkg-config's link line
# also names its sequential MUMPS, which defines MPI_Init as a stub, and a direct dependency
# on it would put that stub ahead of OpenMPI's in kurmet-worker.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED ipopt)
find_library(IPOPT_LIBRARY ipopt REQUIRED HINTS ${IPOPT_LIBRARY_DIRS})
add_library(kurmet_tuner
  batch_evaluator.cpp
  calibration.cpp
  drop_log.cpp
  evaluation_deadline.cpp
  evaluation_wire.cpp
  ipopt_search.cpp
  job_manager.cpp
  job_problem.cpp
  job_spec.cpp
  job_store.cpp
  hop_tuning.cpp
  jump_tuning.cpp
  training_job.cpp
  adaptation_job.cpp
  mpi_evaluator.cpp
  nlopt_search.cpp
  optimiser.cpp
  pareto_front.cpp
  population_search.cpp
  problem.cpp
  run_book.cpp
)
target_include_directories(kurmet_tuner PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(kurmet_tuner SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
target_compile_definitions(kurmet_tuner PRIVATE ${IPOPT_CFLAGS_OTHER})
target_link_libraries(kurmet_tuner PUBLIC kurmet_control PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE kurmet_warnings NLopt::nlopt Pagmo::pagmo SQLite::SQLite3
                      ${IPOPT_LIBRARY}
                      spdlog::spdlog)
add_subdirectory(worker)
if(KURMET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
