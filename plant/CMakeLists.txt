# plant: the KURMET robot as a hybrid ODE (depends on nothing else of ours).
add_library(kurmet_plant
  config_location.cpp
  fixed_size_vector_ops.cpp
  force_cache.cpp
  ground_contact.cpp
  held_pose.cpp
  integrator.cpp
  parameter_access.cpp
  plant_config.cpp
  plant_dynamics.cpp
  plant_model.cpp
  plant_sample.cpp
  plant_simulator.cpp
  plant_yaml_edit.cpp
  rigid_body_inertia.cpp
  root_locator.cpp
  sensors.cpp
  simulated_robot.cpp
  yaml_fields.cpp
)
target_include_directories(kurmet_plant PUBLIC ${PROJECT_SOURCE_DIR})
# Every program and test finds its configs in build/share/kurmet/configs (configs/).
add_dependencies(kurmet_plant kurmet_configs)
target_link_libraries(kurmet_plant
  PUBLIC Eigen3::Eigen
  PRIVATE kurmet_warnings yaml-cpp
          SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
if(KURMET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
