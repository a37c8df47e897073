# tests/plant: unit and physics tests of the plant library.
#
# kurmet_plant_tests (label "fast"): every element and every physics check that runs in a few
# seconds at most; the whole executable runs well under 2 minutes on 2 cores (Release).
# kurmet_plant_long_tests (label "long"): longer runs, finer refinement ladders and wider
# sweeps of the same physics (several need more than 10 s each; ~40 s in all).
# Test names carry the prefix "plant." (ctest -R '^plant\.' -L fast).

set(KURMET_PLANT_FAST_TESTS
  actuator_dynamics_test.cpp
  boom_pendulum_test.cpp
  config_test.cpp
  plant_yaml_edit_test.cpp
  conservation_test.cpp
  contact_reset_test.cpp
  contact_step_test.cpp
  dc_motor_test.cpp
  drop_convergence_test.cpp
  drop_physics_test.cpp
  drop_setup_test.cpp
  dynamics_oracle_test.cpp
  force_cache_test.cpp
  gearbox_test.cpp
  ground_contact_test.cpp
  incremental_sincos_test.cpp
  joint_limits_test.cpp
  motor_friction_test.cpp
  rigid_body_test.cpp
  root_locator_test.cpp
  sensors_test.cpp
  servo_test.cpp
  simulator_copy_test.cpp
  stance_test.cpp
  supply_limit_test.cpp
  usea_test.cpp
)

# The physics checks against hand models and thesis figures (the heaviest to compile: about a
# sixth of the sanitizer tree's build) are built in the optimised tree only: the sanitizers
# do not change their numbers, and the plant code they run also runs under the sanitizers in
# the element tests here and in every drop, hop and jump test of control/, tuner/ and server/.
if(KURMET_SANITIZE)
  # drop_convergence_test.cpp stays: it is the one fast test of the explicit Euler integrator.
  list(REMOVE_ITEM KURMET_PLANT_FAST_TESTS conservation_test.cpp drop_physics_test.cpp
       drop_setup_test.cpp dynamics_oracle_test.cpp rigid_body_test.cpp stance_test.cpp)
endif()
add_executable(kurmet_plant_tests ${KURMET_PLANT_FAST_TESTS})
# The drop checks run the drop through control's one runner (tests come last in the
# dependency order, so they may use control).
target_link_libraries(kurmet_plant_tests PRIVATE kurmet_control kurmet_plant kurmet_warnings
                      GTest::gtest_main)
gtest_discover_tests(kurmet_plant_tests TEST_PREFIX "plant." PROPERTIES LABELS fast
                     DISCOVERY_TIMEOUT 60)

if(KURMET_BUILD_LONG_TESTS)
  add_executable(kurmet_plant_long_tests long_physics_test.cpp)
  target_link_libraries(kurmet_plant_long_tests PRIVATE kurmet_control kurmet_plant kurmet_warnings
                        GTest::gtest_main)
  gtest_discover_tests(kurmet_plant_long_tests TEST_PREFIX "plant." PROPERTIES LABELS long
                       DISCOVERY_TIMEOUT 60)
endif()
