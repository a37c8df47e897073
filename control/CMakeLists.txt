# control: controllers and the one runner on top of the robot interface (depends on plant).
add_library(kurmet_control
  cubic_spline.cpp
  drop.cpp
  hop_events.cpp
  host_estimator.cpp
  hopping/hopping_parameters.cpp
  hopping/hopping_state_machine.cpp
  hopping/test_hop.cpp
  runner.cpp
  scripted_hop.cpp
  sequence_kinds.cpp
  simulated_run.cpp
)
target_include_directories(kurmet_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_control PUBLIC kurmet_plant PRIVATE kurmet_warnings yaml-cpp)
