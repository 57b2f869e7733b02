cmake_minimum_required(VERSION 3.22)
# C is enabled on purpose: PCL's VTK dependency breaks configuration of consumers without it.
project(afford VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(AFFORD_BUILD_TESTS "Build the tests" ON)
option(AFFORD_BUILD_BENCH "Build the benchmarks" ON)
option(AFFORD_BUILD_INTEROP "Build the Cyclone DDS interoperability test (needs cyclonedds-dev)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AffordCompileOptions)
include(AffordIdl)
include(GNUInstallDirs)
# Installed data, relative to the prefix (afford::data_dir(), cmake/AffordInstall.cmake).
set(AFFORD_INSTALL_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/afford)

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

# Every executable lands in build/bin so tests and the CLI find the components next to each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(AFFORD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(components)
add_subdirectory(statecharts)
add_subdirectory(scenarios)
add_subdirectory(cli)
if(AFFORD_BUILD_TESTS OR AFFORD_BUILD_BENCH)
  add_subdirectory(tests/perception)  # afford_scene_accuracy
endif()
if(AFFORD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AFFORD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(AffordInstall)
