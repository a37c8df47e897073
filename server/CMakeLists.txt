# server: kurmetd, the gRPC server that owns the robot link (issue 3). Empty until then; the
# target fixes its place in the dependency order.
add_library(kurmet_server INTERFACE)
target_link_libraries(kurmet_server INTERFACE kurmet_tuner)
