# clients: command-line programs (depend on everything below them).
add_executable(kurmet-sim kurmet_sim/main.cpp kurmet_sim/bench.cpp kurmet_sim/cli_common.cpp)
target_link_libraries(kurmet-sim PRIVATE kurmet_control kurmet_plant kurmet_warnings
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

# kurmetctl: the gRPC client of kurmetd; links the server library too, for --local.
add_library(kurmet_ctl kurmetctl/client_errors.cpp kurmetctl/commands.cpp
            kurmetctl/telemetry_csv.cpp)
target_include_directories(kurmet_ctl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_ctl PUBLIC kurmet_server kurmet_proto kurmet_plant
                      PRIVATE kurmet_warnings nlohmann_json::nlohmann_json)
add_executable(kurmetctl kurmetctl/main.cpp)
target_link_libraries(kurmetctl PRIVATE kurmet_ctl kurmet_server kurmet_warnings CLI11::CLI11)
