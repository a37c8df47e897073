# The host's control tick on the Galil link against a running controller (docs/PERFORMANCE.md).
add_executable(kurmet-galil-link-bench link_jitter_bench.cpp)
target_link_libraries(kurmet-galil-link-bench PRIVATE kurmet_galil kurmet_plant kurmet_warnings)
