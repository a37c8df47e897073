# galil: the Galil DMC-4040 protocol layer (reply framing, numbers, the data record, the
# link's configuration and its mapping to the robot interface's types) and the link itself
# (the TCP command channel, the UDP record socket, the robot interface over them). Depends on
# plant for those types, the configuration reader and the start pose.
add_library(kurmet_galil
  command_channel.cpp
  data_record.cpp
  galil_config.cpp
  galil_link.cpp
  link_interlocks.cpp
  link_mapping.cpp
  number_format.cpp
  record_socket.cpp
  reply_parser.cpp
  watchdog_program.cpp
)
target_include_directories(kurmet_galil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_galil PUBLIC kurmet_plant PRIVATE kurmet_warnings yaml-cpp)

# The DMC-4040 emulator (galil-emu).
add_subdirectory(emu)

if(KURMET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
