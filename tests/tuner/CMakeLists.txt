# tests/tuner: the optimiser interface on problems solved by hand, and jump tuning's problem.
add_executable(kurmet_tuner_tests optimiser_test.cpp jump_tuning_test.cpp)
target_link_libraries(kurmet_tuner_tests PRIVATE kurmet_tuner kurmet_control kurmet_plant
                      kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_tuner_tests
  TEST_PREFIX "tuner."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
