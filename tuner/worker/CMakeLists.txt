# kurmet-worker: the OpenMPI workers of the tuner's MPI evaluator (Debian openmpi-bin,
# libopenmpi-dev), launched by the server as `mpirun ... kurmet-worker`.
find_package(MPI REQUIRED COMPONENTS CXX)
add_executable(kurmet-worker kurmet_worker.cpp)
# OpenMPI first, so that its MPI_Init is the one found (tuner/CMakeLists.txt on Ipopt's MUMPS).
target_link_libraries(kurmet-worker PRIVATE MPI::MPI_CXX kurmet_tuner kurmet_warnings)
