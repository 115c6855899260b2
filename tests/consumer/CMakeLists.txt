# A project outside ftcsim that finds the installed core and links it (tests/scripts/install.sh).
cmake_minimum_required(VERSION 3.25)
project(ftcsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(ftcsim 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ftcsim::core)
