cmake_minimum_required(VERSION 3.25)
project(kurmet VERSION 0.1.0 LANGUAGES CXX)

# kurmet: simulate, control and tune the KURMET series-elastic biped.
# Module dependency direction (enforced by the targets below):
#   plant <- control <- tuner <- server <- clients
# galil (the Galil DMC-4040 protocol layer) depends on plant only.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(KURMET_WERROR "Treat compiler warnings as errors" OFF)
option(KURMET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KURMET_BUILD_TESTS "Build the test suite" ON)
option(KURMET_BUILD_LONG_TESTS "Build the long checks (CTest label long) with the test suite" ON)
option(KURMET_BUILD_BENCHMARKS "Build the micro-benchmarks (plant/bench)" ON)
# Off by default so that a build runs on any x86-64 machine (cluster nodes of the tuner may
# differ); on for a box that runs its own builds (docs/PERFORMANCE.md: the hop about 15 %
# faster). Results stay bit-identical: ISO C++ mode does not contract multiply-adds.
option(KURMET_NATIVE_ARCH "Compile for this machine's CPU (-march=native)" OFF)
# Compiles the sources of each target in batches, one translation unit per batch: the
# sources share Eigen, gtest and gRPC, whose parsing and template instantiation are most of
# each file's compile time, so a fresh build is much faster (docs/PERFORMANCE.md §3).
# scripts/test builds this way; off by default, so that editing one file recompiles one
# file. Names at namespace scope must therefore be unique within a target, also in
# anonymous namespaces.
option(KURMET_UNITY_BUILD "Compile each target's sources in batches (unity build)" OFF)
if(KURMET_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_library(kurmet_warnings INTERFACE)
target_compile_options(kurmet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wconversion -Wno-sign-conversion
                       # GCC 12 reports false positives inside Eigen fixed-size expressions.
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(KURMET_WERROR)
  target_compile_options(kurmet_warnings INTERFACE -Werror)
endif()
if(KURMET_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
# Eigen's explicit SSE2 code for 3-vectors writes a result as one packet plus one scalar and
# reads it back as packets straddling the two stores; every such read stalls on failed
# store-to-load forwarding. The plant is all 3- and 6-vectors: scalar Eigen code, left to
# GCC's own vectoriser, runs the hop faster (docs/PERFORMANCE.md) with identical results.
# It also drops Eigen's static alignment, so it is set for every target alike (one ABI).
add_compile_definitions(EIGEN_DONT_VECTORIZE)
if(KURMET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (fuzz/, scripts/fuzz-smoke): every library instrumented for coverage and
# checked by ASan and UBSan; only the fuzz targets link libFuzzer's main.
option(KURMET_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(KURMET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KURMET_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Protobuf 3.21 REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)

# The install layout (README "Installing"); the build tree mirrors it (build/bin,
# build/share/kurmet/configs), and programs find their configs relative to themselves.
set(KURMET_INSTALL_BIN_DIR bin)
set(KURMET_INSTALL_CONFIG_DIR share/kurmet/configs)
set(KURMET_INSTALL_PYTHON_DIR share/kurmet/python)

add_subdirectory(configs)
add_subdirectory(proto)
add_subdirectory(plant)
add_subdirectory(galil)
add_subdirectory(control)
add_subdirectory(tuner)
add_subdirectory(server)
add_subdirectory(clients)
if(KURMET_FUZZ)
  add_subdirectory(fuzz)
endif()

# cmake --install build --prefix DIR: the programs, the configs (configs/CMakeLists.txt) and
# the Python lab example with its generated stubs beside it. The programs link Debian's
# shared libraries only and carry no RUNPATH once installed.
install(TARGETS kurmetd kurmetctl kurmet-sim kurmet-worker galil-emu RUNTIME DESTINATION ${KURMET_INSTALL_BIN_DIR})
install(PROGRAMS clients/python/kurmet_drop_to_csv.py DESTINATION ${KURMET_INSTALL_PYTHON_DIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/python/ DESTINATION ${KURMET_INSTALL_PYTHON_DIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

if(KURMET_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
