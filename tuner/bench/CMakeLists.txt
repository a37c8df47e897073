# How fast the tuner evaluates (docs/PERFORMANCE.md §2b), printed as Markdown, and the jump's
# Pareto front (docs/CONTROL.md §5). The PNG is drawn by the clients' gnuplot runner, compiled
# in (it needs nothing but the standard library and POSIX), not by linking the clients'
# library, which would bring the server and the protos with it.
add_executable(kurmet-tuner-bench tuner_bench.cpp ${PROJECT_SOURCE_DIR}/clients/common/plot.cpp)
target_link_libraries(kurmet-tuner-bench PRIVATE kurmet_tuner kurmet_warnings)
# The calibration's recovery table (docs/CONTROL.md §6).
add_executable(kurmet-calibration-bench calibration_bench.cpp)
target_link_libraries(kurmet-calibration-bench PRIVATE kurmet_tuner kurmet_warnings)
# Hop tuning's sweep and results (docs/CONTROL.md §4).
add_executable(kurmet-hop-tuning-bench hop_tuning_bench.cpp)
target_link_libraries(kurmet-hop-tuning-bench PRIVATE kurmet_tuner kurmet_warnings)
