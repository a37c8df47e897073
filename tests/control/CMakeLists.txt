# tests/control: the motion building blocks of control/ (App. B spline, scripted hop).
# Every test here is fast (the scripted hop simulates ~1 s of plant in well under a second).
add_executable(kurmet_control_tests cubic_spline_test.cpp hop_events_test.cpp host_estimator_test.cpp
               fuzzy_hopping_test.cpp hopping_state_machine_test.cpp runner_test.cpp
               scripted_hop_test.cpp)
target_link_libraries(kurmet_control_tests PRIVATE kurmet_control kurmet_plant kurmet_warnings
                      GTest::gtest_main)
gtest_discover_tests(kurmet_control_tests
  TEST_PREFIX "control."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)

# The long check (label "long"): the full rulebase training against the shipped one.
add_executable(kurmet_control_long_tests long_training_test.cpp)
target_link_libraries(kurmet_control_long_tests PRIVATE kurmet_control kurmet_plant
                      kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_control_long_tests
  TEST_PREFIX "control."
  PROPERTIES LABELS long TIMEOUT 900
  DISCOVERY_TIMEOUT 60)
