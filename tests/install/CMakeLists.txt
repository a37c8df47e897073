# tests/install: cmake --install into a temporary prefix, then the installed programs run
# from outside the source and build trees and must find the installed configs
# (check_install.py says what each check proves).
set(install_check ${CMAKE_CURRENT_SOURCE_DIR}/check_install.py)
foreach(check layout installed order not-found)
  string(REPLACE "-" "_" name ${check})
  add_test(NAME install.${name}
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${install_check} --cmake ${CMAKE_COMMAND}
                   --build-dir ${CMAKE_BINARY_DIR} --source-dir ${PROJECT_SOURCE_DIR} ${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Every cmake --install writes BUILD/install_manifest.txt: one install at a time.
  set_tests_properties(install.${name} PROPERTIES LABELS fast TIMEOUT 300
                       RESOURCE_LOCK kurmet_install_manifest)
endforeach()
