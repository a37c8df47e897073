# control: trajectories and motion sequences on top of the robot interface (depends on plant).
add_library(kurmet_control
  cubic_spline.cpp
  scripted_hop.cpp
)
target_include_directories(kurmet_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_control PUBLIC kurmet_plant PRIVATE kurmet_warnings)
