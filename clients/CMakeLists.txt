# clients: command-line programs (depend on everything below them).

# What both programs share: the plant options, the sequence commands made from the kinds,
# the output of a sequence, the hop files and plot, rulebase training, PNG plots by gnuplot.
add_library(kurmet_clients_common common/plant_options.cpp common/plot.cpp
            common/sequence_options.cpp common/sequence_output.cpp common/hop_files.cpp
            common/hop_plot.cpp common/jump_plot.cpp common/rulebase_train.cpp)
target_include_directories(kurmet_clients_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_clients_common PUBLIC kurmet_server kurmet_tuner kurmet_control kurmet_proto
                      CLI11::CLI11 PRIVATE kurmet_warnings nlohmann_json::nlohmann_json)

add_executable(kurmet-sim kurmet_sim/main.cpp kurmet_sim/bench.cpp)
target_link_libraries(kurmet-sim PRIVATE kurmet_clients_common kurmet_warnings
                      nlohmann_json::nlohmann_json)

# kurmetctl: the gRPC client of kurmetd; links the server library too, for --local.
add_library(kurmet_ctl kurmetctl/client_errors.cpp kurmetctl/commands.cpp kurmetctl/job_commands.cpp
            kurmetctl/rulebase_commands.cpp kurmetctl/rulebase_curves.cpp
            kurmetctl/server_channel.cpp
            kurmetctl/telemetry_csv.cpp)
target_include_directories(kurmet_ctl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_ctl PUBLIC kurmet_clients_common kurmet_server kurmet_proto
                      PRIVATE kurmet_warnings nlohmann_json::nlohmann_json)
add_executable(kurmetctl kurmetctl/main.cpp)
target_link_libraries(kurmetctl PRIVATE kurmet_ctl kurmet_warnings CLI11::CLI11)
