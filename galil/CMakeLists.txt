# galil: the Galil DMC-4040 protocol layer (reply framing, numbers, the data record, the
# link's configuration and its mapping to the robot interface's types). Depends on plant
# for those types and the configuration reader; nothing here opens a socket.
add_library(kurmet_galil
  data_record.cpp
  galil_config.cpp
  link_mapping.cpp
  number_format.cpp
  reply_parser.cpp
)
target_include_directories(kurmet_galil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_galil PUBLIC kurmet_plant PRIVATE kurmet_warnings yaml-cpp)
