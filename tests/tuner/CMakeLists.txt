# tests/tuner: the optimiser interface (and its resume and budgets) on problems solved by
# hand, the multi-objective search and its Pareto front (ZDT1), jump tuning's problem, the
# job store, the job manager (nsga2 jobs' specs and results too), and the MPI evaluator on
# loopback (mpirun -np 3).
find_package(SQLite3 REQUIRED)  # job_store_test writes a schema 1 database by hand
add_executable(kurmet_tuner_tests optimiser_test.cpp optimiser_resume_test.cpp
               population_search_test.cpp pareto_search_test.cpp jump_tuning_test.cpp
               job_store_test.cpp job_manager_test.cpp mpi_evaluator_test.cpp
               ipopt_search_test.cpp calibration_test.cpp calibration_job_test.cpp evaluation_timeout_test.cpp
               job_pareto_test.cpp hop_tuning_test.cpp training_job_test.cpp
               tuned_hopping_test.cpp adaptation_job_test.cpp)
target_compile_definitions(kurmet_tuner_tests PRIVATE
                           KURMET_WORKER_PATH="$<TARGET_FILE:kurmet-worker>")
add_dependencies(kurmet_tuner_tests kurmet-worker)
target_link_libraries(kurmet_tuner_tests PRIVATE kurmet_test_temporary_directory kurmet_tuner kurmet_control kurmet_plant
                      kurmet_warnings SQLite::SQLite3 GTest::gtest_main)
gtest_discover_tests(kurmet_tuner_tests
  TEST_PREFIX "tuner."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
