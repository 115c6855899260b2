cmake_minimum_required(VERSION 3.25)
project(ftcsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FTCSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FTCSIM_BUILD_BENCH "Build the Google Benchmark benchmarks" ON)
option(FTCSIM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Warnings as an unexported interface target.
add_library(ftcsim_warnings INTERFACE)
target_compile_options(ftcsim_warnings INTERFACE -Wall -Wextra -pedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)  # GCC 12 false positive in std::string operator+ (GCC bug 105651)

if(FTCSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and commit, refreshed on every build (not only at configure time).
add_custom_target(ftcsim_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/version.cpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.cpp
  COMMENT "ftcsim version info")

# Layer 1: the core model. Eigen only, no I/O.
add_library(ftcsim_core
  src/core/kinematics.cpp
  src/core/model.cpp
  src/core/metrics.cpp
  src/core/simulate.cpp
  src/core/fdi.cpp
  src/core/underactuated.cpp
  src/core/allocation/problem.cpp
  src/core/allocation/cgi.cpp
  src/core/allocation/wls.cpp
  src/core/allocation/direct.cpp
  src/core/paths.cpp
  src/core/number_text.cpp
  src/core/error.cpp)
target_include_directories(ftcsim_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>)
target_link_libraries(ftcsim_core PUBLIC Eigen3::Eigen PRIVATE ftcsim_warnings)
add_library(ftcsim::core ALIAS ftcsim_core)

# Layer 2: YAML in, CSV/JSON out.
add_library(ftcsim_io
  src/io/yaml_tree.cpp
  src/io/scenario_reader.cpp
  src/io/reference_csv.cpp
  src/io/scenario_writer.cpp
  src/io/outputs.cpp
  src/io/atomic_file.cpp
  src/io/sha256.cpp
  src/io/json_text.cpp
  src/io/run.cpp
  src/io/sweep_grid.cpp
  src/io/sweep_case.cpp
  src/io/sweep_planner.cpp
  src/io/sweep_runner.cpp
  src/io/sweep_groups.cpp
  src/io/sweep_dir.cpp
  src/io/sweep_writer.cpp
  src/io/sweep_merge.cpp
  ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_dependencies(ftcsim_io ftcsim_version_info)
# yaml-cpp is public: its types appear in include/ftcsim/io/yaml_tree.hpp.
target_link_libraries(ftcsim_io PUBLIC ftcsim::core fmt::fmt nlohmann_json::nlohmann_json yaml-cpp
                      PRIVATE Threads::Threads ftcsim_warnings)
add_library(ftcsim::io ALIAS ftcsim_io)

# Layer 3: the thin CLI.
add_executable(ftcsim src/cli/main.cpp src/cli/cmd_run.cpp src/cli/cmd_sweep.cpp)
target_link_libraries(ftcsim PRIVATE ftcsim::io CLI11::CLI11 ftcsim_warnings)

if(FTCSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FTCSIM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()
