# Tests live in tests/<module>/ beside the behaviour they pin. Fast by default; long checks
# carry the CTest label "long" (run them with ctest -L long; CI runs both).
include(GoogleTest)
add_subdirectory(plant)
add_subdirectory(galil)
add_subdirectory(control)
add_subdirectory(tuner)
add_subdirectory(server)
add_subdirectory(clients)
add_subdirectory(install)
# The fuzz targets' bounded runs: under the sanitizers only, where a broken contract shows
# (scripts/fuzz-smoke runs libFuzzer on them).
if(KURMET_SANITIZE)
  add_subdirectory(fuzz)
endif()
