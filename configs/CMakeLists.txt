# configs: the configuration files (every *.yaml and *.json under configs/). Programs find them at run
# time in <directory of the program>/../share/kurmet/configs (plant/config_location.hpp), so
# the build tree mirrors the install layout: build/bin/ and build/share/kurmet/configs/,
# where each file is copied again whenever it changes. No path is compiled into a program.
set(KURMET_BUILD_CONFIG_DIR ${CMAKE_BINARY_DIR}/share/kurmet/configs)
set(KURMET_BUILD_CONFIG_DIR ${KURMET_BUILD_CONFIG_DIR} PARENT_SCOPE)

file(GLOB_RECURSE config_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.yaml
     *.json)

# A config removed from the source tree goes from the build tree too (at the re-configure
# that the glob triggers), so that build/ and an install never carry one that is gone: any
# copied file or directory that is no longer in configs/ empties the copy, made again below.
file(GLOB_RECURSE copied LIST_DIRECTORIES true RELATIVE ${KURMET_BUILD_CONFIG_DIR}
     ${KURMET_BUILD_CONFIG_DIR}/*)
set(stale FALSE)
foreach(entry IN LISTS copied)
  if(IS_DIRECTORY ${KURMET_BUILD_CONFIG_DIR}/${entry})
    set(used FALSE)
    foreach(file IN LISTS config_files)
      string(FIND "${file}" "${entry}/" at)
      if(at EQUAL 0)
        set(used TRUE)
      endif()
    endforeach()
    if(NOT used)
      set(stale TRUE)
    endif()
  elseif(NOT entry IN_LIST config_files)
    set(stale TRUE)
  endif()
endforeach()
if(stale)
  file(REMOVE_RECURSE ${KURMET_BUILD_CONFIG_DIR})
endif()

set(outputs)
foreach(file IN LISTS config_files)
  add_custom_command(
    OUTPUT ${KURMET_BUILD_CONFIG_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file}
            ${KURMET_BUILD_CONFIG_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file}
    COMMENT "config ${file}"
    VERBATIM)
  list(APPEND outputs ${KURMET_BUILD_CONFIG_DIR}/${file})
endforeach()
# kurmet_plant depends on this target, so every program and test has its configs.
add_custom_target(kurmet_configs ALL DEPENDS ${outputs})

install(DIRECTORY ${KURMET_BUILD_CONFIG_DIR}/ DESTINATION ${KURMET_INSTALL_CONFIG_DIR})
