# tests/galil: the Galil DMC-4040 protocol layer (galil/): replies split at every byte
# boundary, the protocol brief's conformance cases that concern parsing (shared/research/
# galil.md §6), numbers, the data record, the link's configuration and its mapping to the
# robot interface. All fast (the executable runs well under 2 s). Test names carry the
# prefix "galil." (ctest -R '^galil\.').
add_executable(kurmet_galil_tests
  command_channel_test.cpp
  data_record_test.cpp
  galil_config_test.cpp
  link_interlocks_test.cpp
  link_mapping_test.cpp
  number_format_test.cpp
  reply_parser_test.cpp
)
target_link_libraries(kurmet_galil_tests PRIVATE kurmet_galil kurmet_plant kurmet_warnings
                      GTest::gtest_main)
gtest_discover_tests(kurmet_galil_tests TEST_PREFIX "galil." PROPERTIES LABELS fast
                     DISCOVERY_TIMEOUT 60)

# The link against galil-emu over loopback sockets (a real emulator process per test). In
# the sanitizer tree the emulator runs at a quarter of real time (--speed 0.25), so that the
# slower link keeps its pace: every figure these tests check is in the controller's samples.
if(TARGET galil-emu)
  add_executable(kurmet_galil_link_tests galil_link_test.cpp
                 ${PROJECT_SOURCE_DIR}/tests/listening_process.cpp)
  target_compile_definitions(kurmet_galil_link_tests PRIVATE
                             KURMET_GALIL_EMU_PATH="$<TARGET_FILE:galil-emu>")
  add_dependencies(kurmet_galil_link_tests galil-emu)
  target_link_libraries(kurmet_galil_link_tests PRIVATE kurmet_test_temporary_directory kurmet_galil kurmet_control kurmet_plant
                        kurmet_warnings GTest::gtest_main)
  target_include_directories(kurmet_galil_link_tests PRIVATE ${PROJECT_SOURCE_DIR})
  if(KURMET_SANITIZE)
    target_compile_definitions(kurmet_galil_link_tests PRIVATE KURMET_GALIL_TEST_EMU_SPEED="0.25")
  else()
    target_compile_definitions(kurmet_galil_link_tests PRIVATE KURMET_GALIL_TEST_EMU_SPEED="1")
  endif()
  # galil_realtime: the tests whose processes run SCHED_FIFO (galil-emu, the link's thread,
  # kurmetd with a Galil) take turns, so that they contend with ordinary load only, never
  # with each other's real-time threads on the 2 cores.
  gtest_discover_tests(kurmet_galil_link_tests TEST_PREFIX "galil.link." PROPERTIES LABELS fast
                       TIMEOUT 120 RESOURCE_LOCK galil_realtime DISCOVERY_TIMEOUT 60)
endif()

# galil-emu (galil/emu/): its controller core against the brief's conformance cases and hand
# calculations, and the binary over loopback sockets. Fast (a few seconds in all).
if(TARGET galil-emu)
  add_executable(kurmet_galil_emu_tests
    emu_conformance_test.cpp
    emu_contour_test.cpp
    emu_hand_test.cpp
    emu_server_test.cpp
    emu_servo_test.cpp
    emu_watchdog_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/listening_process.cpp
  )
  target_compile_definitions(kurmet_galil_emu_tests PRIVATE
                             KURMET_GALIL_EMU_PATH="$<TARGET_FILE:galil-emu>")
  add_dependencies(kurmet_galil_emu_tests galil-emu)
  target_link_libraries(kurmet_galil_emu_tests PRIVATE kurmet_test_temporary_directory kurmet_galil_emu kurmet_galil kurmet_plant
                        kurmet_warnings GTest::gtest_main)
  gtest_discover_tests(kurmet_galil_emu_tests TEST_PREFIX "galil." PROPERTIES LABELS fast
                       TIMEOUT 60 RESOURCE_LOCK galil_realtime DISCOVERY_TIMEOUT 60)
endif()

# The independent Python client against galil-emu (galil.conformance).
add_subdirectory(conformance)
