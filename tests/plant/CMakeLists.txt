# tests/plant: unit and physics tests of the plant library.
#
# kurmet_plant_tests (label "fast"): every element and every physics check that runs in a few
# seconds at most; the whole executable runs well under 2 minutes on 2 cores (Release).
# kurmet_plant_long_tests (label "long"): checks that need more than ~10 s each.

set(KURMET_PLANT_FAST_TESTS
  actuator_dynamics_test.cpp
  boom_pendulum_test.cpp
  config_test.cpp
  conservation_test.cpp
  dc_motor_test.cpp
  drop_convergence_test.cpp
  gearbox_test.cpp
  ground_contact_test.cpp
  hop_events_test.cpp
  joint_limits_test.cpp
  rigid_body_test.cpp
  sensors_test.cpp
  servo_test.cpp
  stance_test.cpp
  usea_test.cpp
)

add_executable(kurmet_plant_tests ${KURMET_PLANT_FAST_TESTS})
target_link_libraries(kurmet_plant_tests PRIVATE kurmet_plant kurmet_warnings GTest::gtest_main)
gtest_discover_tests(kurmet_plant_tests PROPERTIES LABELS fast DISCOVERY_TIMEOUT 60)
