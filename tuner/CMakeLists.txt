# tuner: optimisation over state-machine parameters (issue 11): the problem interface, one
# optimiser interface over NLopt (Debian libnlopt-cxx-dev), and jump tuning. Model
# calibration, population search, rulebase training jobs, persistence and the service come
# later.
find_package(NLopt REQUIRED)
add_library(kurmet_tuner
  jump_tuning.cpp
  optimiser.cpp
  problem.cpp
)
target_include_directories(kurmet_tuner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kurmet_tuner PUBLIC kurmet_control PRIVATE kurmet_warnings NLopt::nlopt)
