# galil/emu: galil-emu, a plant-backed emulator of the Galil DMC-4040 (shared/research/
# galil.md): the controller core without sockets (kurmet_galil_emu, unit-tested directly)
# and the executable that serves it over TCP and UDP.
add_library(kurmet_galil_emu
  command_interpreter.cpp
  command_syntax.cpp
  contour_buffer.cpp
  downloaded_program.cpp
  emulated_controller.cpp
  emulated_plant.cpp
  error_codes.cpp
  galil_sensors.cpp
  operands.cpp
  reply_format.cpp
  servo_filter.cpp
)
target_include_directories(kurmet_galil_emu PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_galil_emu PUBLIC kurmet_galil kurmet_plant PRIVATE kurmet_warnings)

find_package(Threads REQUIRED)
add_library(kurmet_galil_emu_server emulator_options.cpp emulator_server.cpp)
target_include_directories(kurmet_galil_emu_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_galil_emu_server PUBLIC kurmet_galil_emu PRIVATE kurmet_warnings
                      Threads::Threads)

add_executable(galil-emu main.cpp)
target_link_libraries(galil-emu PRIVATE kurmet_galil_emu_server kurmet_warnings)
