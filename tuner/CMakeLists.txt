# tuner: optimisation over state-machine parameters (issue 11): the problem interface, one
# optimiser interface over NLopt (Debian libnlopt-cxx-dev), jump tuning, and the jobs: their
# specs, their problems, the SQLite store (Debian libsqlite3-dev) and the manager that
# queues and runs them. The service over it is server/tuner_service.
find_package(NLopt REQUIRED)
find_package(SQLite3 REQUIRED)
add_library(kurmet_tuner
  job_manager.cpp
  job_problem.cpp
  job_spec.cpp
  job_store.cpp
  jump_tuning.cpp
  optimiser.cpp
  problem.cpp
)
target_include_directories(kurmet_tuner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_tuner PUBLIC kurmet_control PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE kurmet_warnings NLopt::nlopt SQLite::SQLite3 spdlog::spdlog)
