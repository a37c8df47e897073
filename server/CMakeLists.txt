# server: kurmetd and the library behind it (also used in-process by kurmetctl --local and
# the tests): the robot owner and its control thread, the services, the operation store,
# the tuner's jobs.
add_library(kurmet_server
  bounded_text.cpp
  call_auth.cpp
  call_end.cpp
  galil_robot_backend.cpp
  operations.cpp
  operations_service.cpp
  request_log.cpp
  robot_owner.cpp
  robot_service.cpp
  sequence_job.cpp
  sequence_proto.cpp
  sequence_stream.cpp
  server_runtime.cpp
  sim_robot_backend.cpp
  small_file.cpp
  status_details.cpp
  telemetry_hub.cpp
  telemetry_proto.cpp
  tls_credentials.cpp
  tuner_proto.cpp
  tuner_service.cpp
)
target_include_directories(kurmet_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_server
  PUBLIC kurmet_tuner kurmet_control kurmet_galil kurmet_plant kurmet_proto gRPC::grpc++ spdlog::spdlog
  PRIVATE kurmet_warnings gRPC::grpc++_reflection)

add_executable(kurmetd main.cpp)
target_link_libraries(kurmetd PRIVATE kurmet_server kurmet_warnings CLI11::CLI11)
