# Tests live in tests/<module>/ beside the behaviour they pin. Fast by default; long checks
# carry the CTest label "long" (run them with ctest -L long; CI runs both).
include(GoogleTest)
# The tests that drive processes at the controller's real 1 kHz pace against deadlines of a
# few milliseconds (kurmetd on the Galil backend) are built in the optimised tree only: under
# the sanitizers those processes run several times slower and the deadlines fail, not the
# code. The sanitizers still see the link itself (tests/galil's link tests, with the emulator
# slowed), its framing and parsing (tests/galil's unit tests, tests/fuzz) and the emulator.
if(KURMET_SANITIZE)
  set(KURMET_REAL_TIME_TESTS OFF)
else()
  set(KURMET_REAL_TIME_TESTS ON)
endif()
# The tests' temporary directories, removed when each test program exits.
add_library(kurmet_test_temporary_directory STATIC temporary_directory.cpp)
target_include_directories(kurmet_test_temporary_directory PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_test_temporary_directory PRIVATE kurmet_warnings)
add_subdirectory(plant)
add_subdirectory(galil)
add_subdirectory(control)
add_subdirectory(tuner)
add_subdirectory(server)
add_subdirectory(clients)
# The install checks test the installed layout, which the sanitizers add nothing to.
if(NOT KURMET_SANITIZE)
  add_subdirectory(install)
endif()
# The fuzz targets' bounded runs: under the sanitizers only, where a broken contract shows
# (scripts/fuzz-smoke runs libFuzzer on them).
if(KURMET_SANITIZE)
  add_subdirectory(fuzz)
endif()
