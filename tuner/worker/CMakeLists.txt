# kurmet-worker: the OpenMPI workers of the tuner's MPI evaluator (Debian openmpi-bin,
# libopenmpi-dev), launched by the server as `mpirun ... kurmet-worker`.
find_package(MPI REQUIRED COMPONENTS CXX)
add_executable(kurmet-worker kurmet_worker.cpp)
target_link_libraries(kurmet-worker PRIVATE kurmet_tuner kurmet_warnings MPI::MPI_CXX)
