# tests/control: the controllers and their building blocks (App. B spline, host estimators,
# the runner, the scripted hop, the hopping state machine, fuzzy hopping, the fuzzy module).
# Every test here is fast but the long check at the end.
add_executable(kurmet_control_tests cubic_spline_test.cpp hop_events_test.cpp host_estimator_test.cpp
               flight_velocity_test.cpp fuzzy_hopping_test.cpp hopping_state_machine_test.cpp
               motor_current_monitor_test.cpp
               runner_test.cpp
               scripted_hop_test.cpp high_jump_test.cpp)
target_link_libraries(kurmet_control_tests PRIVATE kurmet_test_temporary_directory kurmet_control kurmet_plant kurmet_warnings
                      GTest::gtest_main)
gtest_discover_tests(kurmet_control_tests
  TEST_PREFIX "control."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)

# The fuzzy controller (control/fuzzy): membership, inference, files, FLL, adaptation.
add_executable(kurmet_fuzzy_tests fuzzy_adaptation_test.cpp fuzzy_fll_test.cpp
               fuzzy_membership_test.cpp fuzzy_rulebase_file_test.cpp fuzzy_rulebase_test.cpp)
target_link_libraries(kurmet_fuzzy_tests PRIVATE kurmet_test_temporary_directory kurmet_control kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_fuzzy_tests
  TEST_PREFIX "control."
  PROPERTIES LABELS fast TIMEOUT 120
  DISCOVERY_TIMEOUT 60)

# The inference against fuzzylite 6.0 (test only: the controller does not depend on it).
# Debian ships no CMake package for it, only pkg-config (whose Version field is empty).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
add_executable(kurmet_fuzzylite_check fuzzylite_check_test.cpp)
target_link_libraries(kurmet_fuzzylite_check PRIVATE kurmet_test_temporary_directory kurmet_control kurmet_warnings
                      PkgConfig::FUZZYLITE GTest::gtest_main)
gtest_discover_tests(kurmet_fuzzylite_check
  TEST_PREFIX "control."
  PROPERTIES LABELS fast TIMEOUT 120
  DISCOVERY_TIMEOUT 60)

# The long checks (label "long"): the full rulebase training against the shipped one, and
# hopping on the default integrator against the reference integrator.
if(KURMET_BUILD_LONG_TESTS)
  add_executable(kurmet_control_long_tests long_training_test.cpp long_integrator_fidelity_test.cpp)
  target_link_libraries(kurmet_control_long_tests PRIVATE kurmet_test_temporary_directory kurmet_control kurmet_plant
                        kurmet_warnings GTest::gtest_main)
  gtest_discover_tests(kurmet_control_long_tests
    TEST_PREFIX "control."
    PROPERTIES LABELS long TIMEOUT 900
    DISCOVERY_TIMEOUT 60)
endif()
