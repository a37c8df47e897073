# tests/tuner: the optimiser interface (and its resume and budgets) on a problem solved by
# hand, jump tuning's problem, the job store and the job manager.
add_executable(kurmet_tuner_tests optimiser_test.cpp optimiser_resume_test.cpp
               population_search_test.cpp jump_tuning_test.cpp job_store_test.cpp
               job_manager_test.cpp)
target_link_libraries(kurmet_tuner_tests PRIVATE kurmet_tuner kurmet_control kurmet_plant
                      kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_tuner_tests
  TEST_PREFIX "tuner."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
