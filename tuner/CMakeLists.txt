# tuner: optimisation over state-machine parameters (issue 11): the problem interface, one
# optimiser interface over NLopt (Debian libnlopt-cxx-dev) and pagmo2 (libpagmo-dev), the
# batch evaluator, jump tuning, and the jobs: their
# specs, their problems, the SQLite store (Debian libsqlite3-dev) and the manager that
# queues and runs them. The service over it is server/tuner_service.
find_package(NLopt REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(pagmo REQUIRED)
add_library(kurmet_tuner
  batch_evaluator.cpp
  evaluation_wire.cpp
  job_manager.cpp
  job_problem.cpp
  job_spec.cpp
  job_store.cpp
  jump_tuning.cpp
  mpi_evaluator.cpp
  nlopt_search.cpp
  optimiser.cpp
  population_search.cpp
  problem.cpp
  run_book.cpp
)
target_include_directories(kurmet_tuner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_tuner PUBLIC kurmet_control PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE kurmet_warnings NLopt::nlopt Pagmo::pagmo SQLite::SQLite3
                      spdlog::spdlog)
add_subdirectory(worker)
if(KURMET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
