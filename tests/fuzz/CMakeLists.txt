# tests/fuzz: each libFuzzer target of fuzz/ built with the test suite's compiler (and, in
# the sanitizer tree, under ASan and UBSan) and driven by replay_main.cpp: the shipped files
# the parser reads and the kept corpus (fuzz/corpus/: inputs that once broke a parser), then
# a bounded run of random mutations of them. scripts/fuzz-smoke runs the coverage-guided
# libFuzzer on the same targets (clang only).
function(kurmet_fuzz_replay name seconds)
  add_executable(${name}_replay ${PROJECT_SOURCE_DIR}/fuzz/${name}.cpp replay_main.cpp)
  target_link_libraries(${name}_replay PRIVATE ${ARGN} kurmet_warnings)
  target_compile_definitions(${name}_replay PRIVATE KURMET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(inputs ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
  add_test(NAME fuzz.${name}
           COMMAND ${name}_replay --seconds ${seconds} ${inputs} ${KURMET_FUZZ_SEEDS_${name}})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fast TIMEOUT 120)
endfunction()

set(KURMET_FUZZ_SEEDS_fuzz_hop_profile ${PROJECT_SOURCE_DIR}/configs/profiles)
set(KURMET_FUZZ_SEEDS_fuzz_rulebase ${PROJECT_SOURCE_DIR}/configs/rulebase)
set(KURMET_FUZZ_SEEDS_fuzz_plant_config ${PROJECT_SOURCE_DIR}/configs/plant)
kurmet_fuzz_replay(fuzz_galil_reply_parser 3 kurmet_galil)
kurmet_fuzz_replay(fuzz_galil_data_record 2 kurmet_galil)
kurmet_fuzz_replay(fuzz_hop_profile 3 kurmet_control)
kurmet_fuzz_replay(fuzz_rulebase 3 kurmet_control)
kurmet_fuzz_replay(fuzz_plant_config 3 kurmet_plant)
