# tests/galil: the Galil DMC-4040 protocol layer (galil/): replies split at every byte
# boundary, the protocol brief's conformance cases that concern parsing (shared/research/
# galil.md §6), numbers, the data record, the link's configuration and its mapping to the
# robot interface. All fast (the executable runs well under 2 s). Test names carry the
# prefix "galil." (ctest -R '^galil\.').
add_executable(kurmet_galil_tests
  data_record_test.cpp
  galil_config_test.cpp
  link_mapping_test.cpp
  number_format_test.cpp
  reply_parser_test.cpp
)
target_link_libraries(kurmet_galil_tests PRIVATE kurmet_galil kurmet_plant kurmet_warnings
                      GTest::gtest_main)
gtest_discover_tests(kurmet_galil_tests TEST_PREFIX "galil." PROPERTIES LABELS fast
                     DISCOVERY_TIMEOUT 60)
