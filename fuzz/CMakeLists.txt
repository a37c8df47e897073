# fuzz: libFuzzer targets for the parsers that read what another machine or a user wrote
# (KURMET_FUZZ, clang only; scripts/fuzz-smoke builds them in a tree of their own and runs
# each for a bounded time). The whole tree is then compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt), so the libraries
# under test are instrumented too; only these targets link libFuzzer's main.
function(kurmet_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} kurmet_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE KURMET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

kurmet_fuzz_target(fuzz_galil_reply_parser kurmet_galil)
kurmet_fuzz_target(fuzz_galil_data_record kurmet_galil)
kurmet_fuzz_target(fuzz_hop_profile kurmet_control)
kurmet_fuzz_target(fuzz_rulebase kurmet_control)
kurmet_fuzz_target(fuzz_plant_config kurmet_plant)

add_custom_target(kurmet_fuzz_targets DEPENDS fuzz_galil_reply_parser fuzz_galil_data_record
                  fuzz_hop_profile fuzz_rulebase fuzz_plant_config)
