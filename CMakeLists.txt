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
option(FTCSIM_WERROR "Treat compiler warnings as errors (scripts/test.sh, and so CI, turns it on for the Release build)" OFF)
option(FTCSIM_UNITY "Compile the I/O layer, the CLI and the tests as unity batches (docs/performance.md, \"Build time\")" ON)
set(FTCSIM_UNITY_BATCH 4 CACHE STRING "Sources per unity batch")
# Their sources parse and instantiate the same large headers (nlohmann/json, CLI11, Catch2, Eigen); in batches that
# work is done once per batch. The core is left as it is: its machine code, which the benchmarks time, stays the same.
function(ftcsim_unity target)
  if(FTCSIM_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${FTCSIM_UNITY_BATCH})
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings as an unexported interface target.
add_library(ftcsim_warnings INTERFACE)
target_compile_options(ftcsim_warnings INTERFACE -Wall -Wextra -pedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>  # GCC 12 false positive in std::string operator+ (GCC bug 105651)
  $<$<BOOL:${FTCSIM_WERROR}>:-Werror>)

if(FTCSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and commit, refreshed on every build (not only at configure time).
add_custom_target(ftcsim_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/version.cpp
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/version.cpp
  COMMENT "ftcsim version info")

# Layer 1: the core model. Eigen only, no I/O.
add_library(ftcsim_core
  src/core/kinematics.cpp
  src/core/model.cpp
  src/core/metrics.cpp
  src/core/simulate.cpp
  src/core/plugin.cpp
  src/core/stepper.cpp
  src/core/batch.cpp
  src/core/dynamics.cpp
  src/core/fdi.cpp
  src/core/detection.cpp
  src/core/underactuated.cpp
  src/core/allocation/effectiveness.cpp
  src/core/allocation/linear.cpp
  src/core/allocation/cgi.cpp
  src/core/allocation/wls.cpp
  src/core/allocation/direct.cpp
  src/core/paths.cpp
  src/core/number_text.cpp
  src/core/error.cpp)
target_include_directories(ftcsim_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ftcsim_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:ftcsim_warnings>)
set_target_properties(ftcsim_core PROPERTIES EXPORT_NAME core)
# The core never reads errno: without it, std::sqrt is one instruction instead of one and a check for the libm
# call that would set errno. No value changes (sqrt is correctly rounded either way).
target_compile_options(ftcsim_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
# The batch kernel, compiled once per instruction set (docs/performance.md, "Batched simulation"): the x86-64
# baseline, and AVX2 with FMA where the compiler targets x86-64; batch.cpp picks one at run time. Contraction off,
# so that every lane computes what the scalar step computes, operation for operation.
set(FTCSIM_BATCH_ISAS portable)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND FTCSIM_BATCH_ISAS avx2)
  target_compile_definitions(ftcsim_core PRIVATE FTCSIM_BATCH_HAVE_AVX2)
endif()
foreach(isa IN LISTS FTCSIM_BATCH_ISAS)
  add_library(ftcsim_batch_${isa} OBJECT src/core/batch_kernel.cpp)
  target_compile_definitions(ftcsim_batch_${isa} PRIVATE FTCSIM_BATCH_ISA=${isa})
  target_compile_options(ftcsim_batch_${isa} PRIVATE -ffp-contract=off $<$<STREQUAL:${isa},avx2>:-mavx2 -mfma>)
  target_include_directories(ftcsim_batch_${isa} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(ftcsim_batch_${isa} PRIVATE ftcsim_warnings)
  set_target_properties(ftcsim_batch_${isa} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(ftcsim_core PRIVATE $<TARGET_OBJECTS:ftcsim_batch_${isa}>)
endforeach()
add_library(ftcsim::core ALIAS ftcsim_core)

# Layer 2: YAML in, CSV/JSON out.
add_library(ftcsim_io
  # format: scenario and sweep files, the reference CSV, the CSV reader
  src/io/format/yaml_tree.cpp
  src/io/format/scenario_reader.cpp
  src/io/format/scenario_writer.cpp
  src/io/format/csv.cpp
  src/io/format/reference_csv.cpp
  src/io/format/sweep_grid.cpp
  src/io/format/sha256.cpp
  src/io/format/text.cpp
  src/io/format/fields.cpp
  # output: summaries, time series, tables, manifests
  src/io/output/outputs.cpp
  src/io/output/atomic_file.cpp
  src/io/output/output_dir.cpp
  src/io/output/json_text.cpp
  src/io/output/run.cpp
  # batch: sweep planning, running, writing, groups, merging, locking
  src/io/batch/sweep_case.cpp
  src/io/batch/sweep_planner.cpp
  src/io/batch/sweep_runner.cpp
  src/io/batch/sweep_groups.cpp
  src/io/batch/sweep_dir.cpp
  src/io/batch/sweep_writer.cpp
  src/io/batch/sweep_merge.cpp
  ${PROJECT_BINARY_DIR}/generated/version.cpp)
add_dependencies(ftcsim_io ftcsim_version_info)
# yaml-cpp is public: its types appear in include/ftcsim/io/format/yaml_tree.hpp.
target_link_libraries(ftcsim_io PUBLIC ftcsim::core fmt::fmt nlohmann_json::nlohmann_json yaml-cpp
                      PRIVATE Threads::Threads OpenSSL::Crypto ftcsim_warnings)
add_library(ftcsim::io ALIAS ftcsim_io)
ftcsim_unity(ftcsim_io)

# Layer 3: the thin CLI.
add_executable(ftcsim src/cli/main.cpp src/cli/cmd_run.cpp src/cli/cmd_validate.cpp src/cli/cmd_sweep.cpp
                      src/cli/cmd_merge.cpp)
target_link_libraries(ftcsim PRIVATE ftcsim::io CLI11::CLI11 ftcsim_warnings)
ftcsim_unity(ftcsim)

# Layer 3, beside the CLI: the thin Python module (docs/python.md), for Debian's /usr/bin/python3. Not in the
# sanitizer build: an instrumented extension cannot be loaded into an uninstrumented interpreter.
option(FTCSIM_PYTHON "Build the Python module when pybind11, Python 3 and numpy are found" ON)
if(FTCSIM_PYTHON AND NOT FTCSIM_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE ftcsim_numpy_missing
                    OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(pybind11_FOUND AND NOT ftcsim_numpy_missing)
    # The module is a shared object: the static libraries it links must be position-independent.
    # -fno-semantic-interposition: calls between their functions stay direct, as without -fPIC.
    set_target_properties(ftcsim_core ftcsim_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(ftcsim_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
    target_compile_options(ftcsim_io PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
    pybind11_add_module(ftcsim_python NO_EXTRAS src/python/module.cpp)  # NO_EXTRAS: no LTO, whose link is minutes
    set_target_properties(ftcsim_python PROPERTIES OUTPUT_NAME _ftcsim
                          LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/ftcsim)
    target_link_libraries(ftcsim_python PRIVATE ftcsim::io ftcsim_warnings)
    target_compile_definitions(ftcsim_python PRIVATE FTCSIM_BENCHMARK_DIR="${PROJECT_SOURCE_DIR}/scenarios/benchmark")
    # The package's Python files beside the extension, copied again whenever one changes.
    file(GLOB ftcsim_python_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/python/ftcsim/*.py)
    set(ftcsim_python_copies)
    foreach(src ${ftcsim_python_sources})
      get_filename_component(name ${src} NAME)
      set(dst ${PROJECT_BINARY_DIR}/python/ftcsim/${name})
      add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dst} DEPENDS ${src})
      list(APPEND ftcsim_python_copies ${dst})
    endforeach()
    add_custom_target(ftcsim_python_package ALL DEPENDS ${ftcsim_python_copies})
    add_dependencies(ftcsim_python ftcsim_python_package)
    # `cmake --install build --component python`: where Debian's python3 looks under the prefix (/usr/local).
    set(FTCSIM_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
        CACHE STRING "Where the ftcsim package installs, relative to CMAKE_INSTALL_PREFIX")
    install(TARGETS ftcsim_python LIBRARY DESTINATION ${FTCSIM_PYTHON_INSTALL_DIR}/ftcsim COMPONENT python)
    install(FILES ${ftcsim_python_sources} DESTINATION ${FTCSIM_PYTHON_INSTALL_DIR}/ftcsim COMPONENT python)
    install(DIRECTORY scenarios/benchmark DESTINATION ${FTCSIM_PYTHON_INSTALL_DIR}/ftcsim/scenarios COMPONENT python)
    set(FTCSIM_PYTHON_BUILT ON)
    message(STATUS "Python module: ${PROJECT_BINARY_DIR}/python/ftcsim (PYTHONPATH=${PROJECT_BINARY_DIR}/python)")
  else()
    message(STATUS "pybind11 2.10 or numpy not found: the Python module is skipped (scripts/install-deps.sh --python)")
  endif()
endif()

# Installed: the CLI, and the core with its headers and a package config, so that another CMake project can
# find_package(ftcsim) and link ftcsim::core (docs/model.md, "Using the core from another project").
install(TARGETS ftcsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ftcsim_core EXPORT ftcsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ftcsim/core DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ftcsim)
install(EXPORT ftcsimTargets NAMESPACE ftcsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftcsim)
configure_package_config_file(cmake/ftcsimConfig.cmake.in ${PROJECT_BINARY_DIR}/ftcsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftcsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ftcsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ftcsimConfig.cmake ${PROJECT_BINARY_DIR}/ftcsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftcsim)

if(FTCSIM_BUILD_TESTS)
  # Catch2 comes with scripts/install-deps.sh --test; the tool builds without it (scripts/main.sh).
  find_package(Catch2 2 QUIET)
  if(Catch2_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "Catch2 2 not found: the tests are skipped (scripts/install-deps.sh --test installs it)")
  endif()
endif()
if(FTCSIM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()
