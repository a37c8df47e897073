# control: controllers and the one runner on top of the robot interface (depends on plant);
# fuzzy/ is the fuzzy controller of Sec. 3.4-3.6 (rulebase, inference, files, adaptation).
add_library(kurmet_control
  ballistic_apex.cpp
  cubic_spline.cpp
  drop.cpp
  fuzzy/adaptation.cpp
  fuzzy/adaptation_file.cpp
  fuzzy/atomic_file.cpp
  fuzzy/fll.cpp
  fuzzy/json_support.cpp
  fuzzy/membership.cpp
  fuzzy/rulebase.cpp
  fuzzy/rulebase_file.cpp
  hop_events.cpp
  hop_sequence.cpp
  host_estimator.cpp
  hopping/fuzzy_hop.cpp
  hopping/hop_profile.cpp
  hopping/hopping_parameters.cpp
  hopping/flight_velocity.cpp
  hopping/hopping_state_machine.cpp
  hopping/motor_current_monitor.cpp
  hopping/rulebase_training.cpp
  hopping/steady_hopping.cpp
  hopping/test_hop.cpp
  jump/high_jump.cpp
  jump/jump_parameters.cpp
  jump_sequence.cpp
  runner.cpp
  scripted_hop.cpp
  sequence_kinds.cpp
  simulated_run.cpp
)
target_include_directories(kurmet_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_control PUBLIC kurmet_plant PRIVATE kurmet_warnings
                      nlohmann_json::nlohmann_json yaml-cpp)
if(KURMET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
