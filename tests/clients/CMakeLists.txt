# tests/clients: the command-line programs run as a user runs them (smoke tests).
# The checks are Python (standard library only) run with Debian's interpreter: another
# python3 may come first on PATH (pyenv, venvs), and later tests need Debian's python3-grpcio.
find_program(KURMET_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT KURMET_SYSTEM_PYTHON3)
  find_program(KURMET_SYSTEM_PYTHON3 NAMES python3 REQUIRED)
endif()

set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_kurmet_sim.py)
set(sim $<TARGET_FILE:kurmet-sim>)

function(kurmet_sim_test name label)
  add_test(NAME clients.kurmet_sim.${name}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${check} ${sim} ${ARGN}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(label STREQUAL "long")
    set(timeout 900)
  else()
    set(timeout 300)
  endif()
  set_tests_properties(clients.kurmet_sim.${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout})
endfunction()

# kurmet-sim drop: the documented JSON shape, the readable table, the CSV trajectory.
kurmet_sim_test(drop_json fast drop-json)
kurmet_sim_test(drop_table fast drop-table)
kurmet_sim_test(drop_csv fast drop-csv ${CMAKE_CURRENT_BINARY_DIR}/drop_trajectory.csv)
# Slow under the sanitizers, where drop_json runs the same code: the Release suite only.
if(NOT KURMET_SANITIZE)
  kurmet_sim_test(drop_pose_sweep fast drop-sweep)
endif()
kurmet_sim_test(scripted_hop_json fast scripted-hop-json)

# Bad input exits with code 2 and names the field at fault.
kurmet_sim_test(drop_rejects_nan_height fast bad-input height -- drop --height nan)
kurmet_sim_test(drop_rejects_negative_duration fast bad-input duration -- drop --duration -1)
kurmet_sim_test(drop_rejects_unknown_plant_key fast
                bad-input no.such.key -- drop --plant-set no.such.key=1)
kurmet_sim_test(drop_rejects_non_numeric_plant_value fast
                bad-input ground.static_friction -- drop --plant-set ground.static_friction=abc)
kurmet_sim_test(drop_rejects_out_of_range_plant_value fast
                bad-input ground.kinetic_friction -- drop --plant-set ground.kinetic_friction=-0.5)
kurmet_sim_test(drop_rejects_unknown_integrator fast bad-input integrator -- drop --integrator rk99)
kurmet_sim_test(bench_rejects_unknown_scenario fast bad-input scenario -- bench --scenario jump)
kurmet_sim_test(scripted_hop_rejects_zero_thrust_time fast
                bad-input thrust_time_s -- scripted-hop --thrust-time 0)

# kurmet-sim bench: measures (a few seconds: the reference and baseline runs included).
kurmet_sim_test(bench_json long bench-json)

# kurmetctl and the Python lab example against a real kurmetd (check_kurmetctl.py).
set(ctl_check ${CMAKE_CURRENT_SOURCE_DIR}/check_kurmetctl.py)
foreach(check local-vs-server drop-csv exit-codes status-stop stop-mid-drop telemetry python-example
              security)
  string(REPLACE "-" "_" name ${check})
  add_test(NAME clients.kurmetctl.${name}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${ctl_check} --bin $<TARGET_FILE_DIR:kurmetctl>
                   --python-example ${PROJECT_SOURCE_DIR}/clients/python/kurmet_drop_to_csv.py
                   --stubs ${CMAKE_BINARY_DIR}/python ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.kurmetctl.${name} PROPERTIES LABELS fast TIMEOUT 300)
endforeach()

set(hop_check ${CMAKE_CURRENT_SOURCE_DIR}/check_hop.py)
foreach(check json adaptation plot)
  add_test(NAME clients.hop.${check}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${hop_check} --bin $<TARGET_FILE_DIR:kurmetctl> ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.hop.${check} PROPERTIES LABELS fast TIMEOUT 300)
endforeach()

set(jump_check ${CMAKE_CURRENT_SOURCE_DIR}/check_jump.py)
# pareto and tune are slow under the sanitizers, where the tuner's jump and nsga2 job tests
# run the same code.
set(jump_checks json params plot)
if(NOT KURMET_SANITIZE)
  list(APPEND jump_checks pareto tune)
endif()
foreach(check ${jump_checks})
  add_test(NAME clients.jump.${check}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${jump_check} --bin $<TARGET_FILE_DIR:kurmetctl>
                   --configs ${PROJECT_SOURCE_DIR}/configs ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.jump.${check} PROPERTIES LABELS fast TIMEOUT 300)
endforeach()

# kurmetctl tune calibrate against kurmet-sim's drop logs (check_calibrate.py); fit is slow
# under the sanitizers, where the tuner's calibration job test runs the same code.
set(calibrate_checks errors)
if(NOT KURMET_SANITIZE)
  list(APPEND calibrate_checks fit)
endif()
foreach(check ${calibrate_checks})
  add_test(NAME clients.calibrate.${check}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_calibrate.py
                   --bin $<TARGET_FILE_DIR:kurmetctl> ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.calibrate.${check} PROPERTIES LABELS fast TIMEOUT 300)
endforeach()

# kurmetctl tune hop, then tune train on the tuned file (check_tune_hop_train.py); the chain
# is slow under the sanitizers, where the tuner's and server's tests run the same code.
set(tune_checks errors)
if(NOT KURMET_SANITIZE)
  list(APPEND tune_checks chain)
endif()
foreach(check ${tune_checks})
  add_test(NAME clients.tune_hop_train.${check}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_tune_hop_train.py
                   --bin $<TARGET_FILE_DIR:kurmetctl> ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.tune_hop_train.${check} PROPERTIES LABELS fast TIMEOUT 300)
endforeach()

# kurmetctl rulebase: files only, no server (check_kurmetctl_rulebase.py).
foreach(check eval show fll curves errors)
  add_test(NAME clients.kurmetctl.rulebase_${check}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_kurmetctl_rulebase.py
                   --kurmetctl $<TARGET_FILE:kurmetctl> ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.kurmetctl.rulebase_${check} PROPERTIES LABELS fast TIMEOUT 120)
endforeach()

# The Table 4.1 profile through kurmetd --robot galil:// on galil-emu against the simulated
# robot, hop by hop (paced to real time: about 20 s).
if(TARGET galil-emu)
  add_test(NAME clients.galil.hop_agreement
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_galil.py
                   $<TARGET_FILE:kurmetctl> $<TARGET_FILE:kurmetd> $<TARGET_FILE:galil-emu>
                   ${PROJECT_SOURCE_DIR}/configs hop-agreement
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(clients.galil.hop_agreement PROPERTIES LABELS long TIMEOUT 600
                       RESOURCE_LOCK galil_realtime)
endif()
