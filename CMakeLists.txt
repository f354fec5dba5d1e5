cmake_minimum_required(VERSION 3.22)
project(pourplan VERSION 0.1.0 LANGUAGES CXX)

# Options: every one is also documented in README.md.
option(POURPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(POURPLAN_WERROR "Treat compiler warnings as errors" OFF)
option(POURPLAN_BUILD_TESTS "Build the unit and integration tests" ON)
option(POURPLAN_BUILD_BENCH "Build the google-benchmark programs in bench/" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PourplanWarnings)
include(PourplanSanitizers)
include(PourplanTesting)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)

# Where the built-in containers, scenes and robots live (overridable at run time with the
# POURPLAN_DATA_DIR environment variable or --data-dir).
set(POURPLAN_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "Built-in data folder")

if(POURPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

add_subdirectory(src/common)
add_subdirectory(src/geometry)
add_subdirectory(src/robot)
add_subdirectory(src/fluid)
add_subdirectory(src/model)
add_subdirectory(src/identify)
add_subdirectory(src/planner)
add_subdirectory(src/scene)
add_subdirectory(apps)

if(POURPLAN_BUILD_TESTS)
  add_subdirectory(tests/integration)
endif()
if(POURPLAN_BUILD_BENCH AND NOT POURPLAN_SANITIZE)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
