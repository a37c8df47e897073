# How fast the tuner evaluates (docs/PERFORMANCE.md §2b), printed as Markdown.
add_executable(kurmet-tuner-bench tuner_bench.cpp)
target_link_libraries(kurmet-tuner-bench PRIVATE kurmet_tuner kurmet_warnings)
