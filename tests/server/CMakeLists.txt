# tests/server: the service layer.
#
# kurmet_server_loopback_tests: a real kurmetd process started on 127.0.0.1 port 0 per test,
#   reached over TCP; runs the shared contract (service_contract_test.cpp) plus reflection,
#   SIGTERM and start-up errors. It links the generated protos and the plant only, never
#   kurmet_server: the reflection client stubs must not share a binary with
#   libgrpc++_reflection (duplicate descriptors abort at start-up).
# kurmet_server_tests: the same contract in-process (ServerRuntime + in-process channel,
#   as kurmetctl --local), plus the units (telemetry hub, sequence stream, operation store,
#   error details) and fault injection through a test backend.
# Every test here is fast: drops are short, or paced to the wall clock and stopped early.
add_library(kurmet_server_test_support STATIC client_support.cpp)
target_include_directories(kurmet_server_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_server_test_support PUBLIC kurmet_proto kurmet_control kurmet_plant
                      kurmet_test_temporary_directory PRIVATE kurmet_warnings)

# The contract is compiled once and linked into both binaries (an object library keeps its
# test registrations, which a static library would let the linker drop).
add_library(kurmet_service_contract_tests OBJECT service_contract_test.cpp)
target_link_libraries(kurmet_service_contract_tests PRIVATE kurmet_server_test_support
                      kurmet_warnings GTest::gtest)

add_executable(kurmet_server_loopback_tests loopback_target.cpp loopback_test.cpp
               kurmetd_process.cpp ${PROJECT_SOURCE_DIR}/tests/listening_process.cpp
               $<TARGET_OBJECTS:kurmet_service_contract_tests>)
target_compile_definitions(kurmet_server_loopback_tests PRIVATE
                           KURMET_KURMETD_PATH="$<TARGET_FILE:kurmetd>")
add_dependencies(kurmet_server_loopback_tests kurmetd)
target_link_libraries(kurmet_server_loopback_tests PRIVATE kurmet_server_test_support
                      kurmet_reflection_client_proto kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_server_loopback_tests
  TEST_PREFIX "server.loopback."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)

# kurmetd --robot galil:// against galil-emu: two processes per test, at real time
# (KURMET_REAL_TIME_TESTS).
if(TARGET galil-emu AND KURMET_REAL_TIME_TESTS)
  add_executable(kurmet_server_galil_tests galil_backend_test.cpp kurmetd_process.cpp
                 ${PROJECT_SOURCE_DIR}/tests/listening_process.cpp)
  target_compile_definitions(kurmet_server_galil_tests PRIVATE
                             KURMET_KURMETD_PATH="$<TARGET_FILE:kurmetd>"
                             KURMET_GALIL_EMU_PATH="$<TARGET_FILE:galil-emu>")
  add_dependencies(kurmet_server_galil_tests kurmetd galil-emu)
  target_link_libraries(kurmet_server_galil_tests PRIVATE kurmet_server_test_support kurmet_galil
                        kurmet_warnings GTest::gtest_main)
  gtest_discover_tests(kurmet_server_galil_tests
    TEST_PREFIX "server.galil."
    PROPERTIES LABELS fast TIMEOUT 120 RESOURCE_LOCK galil_realtime
    DISCOVERY_TIMEOUT 60)
endif()

add_executable(kurmet_server_tests in_process_target.cpp in_process_test.cpp server_units_test.cpp
               hop_sequence_test.cpp jump_sequence_test.cpp tuner_service_test.cpp
               tuner_calibration_test.cpp tuner_pareto_test.cpp
               tuner_hop_test.cpp
               $<TARGET_OBJECTS:kurmet_service_contract_tests>)
target_link_libraries(kurmet_server_tests PRIVATE kurmet_server_test_support kurmet_server
                      kurmet_warnings GTest::gtest_main)
target_compile_definitions(kurmet_server_tests PRIVATE
                           KURMET_WORKER_PATH="$<TARGET_FILE:kurmet-worker>")
add_dependencies(kurmet_server_tests kurmet-worker)
gtest_discover_tests(kurmet_server_tests
  TEST_PREFIX "server.in_process."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)

# kurmet_server_security_tests: TLS, the token and a hostile client against a real kurmetd
# over loopback (security_test.cpp, hostile_client_test.cpp; certificates made by the
# openssl program), and the units behind them (bounded_text_test.cpp).
add_executable(kurmet_server_security_tests security_test.cpp hostile_client_test.cpp
               bounded_text_test.cpp security_support.cpp kurmetd_process.cpp
               ${PROJECT_SOURCE_DIR}/tests/listening_process.cpp)
target_compile_definitions(kurmet_server_security_tests PRIVATE
                           KURMET_KURMETD_PATH="$<TARGET_FILE:kurmetd>")
add_dependencies(kurmet_server_security_tests kurmetd)
target_link_libraries(kurmet_server_security_tests PRIVATE kurmet_server_test_support
                      kurmet_server kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_server_security_tests
  TEST_PREFIX "server.security."
  PROPERTIES LABELS fast TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
