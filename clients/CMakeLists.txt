# clients: command-line programs (depend on everything below them).
add_executable(kurmet-sim kurmet_sim/main.cpp kurmet_sim/bench.cpp kurmet_sim/cli_common.cpp)
target_link_libraries(kurmet-sim PRIVATE kurmet_control kurmet_plant kurmet_warnings
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
