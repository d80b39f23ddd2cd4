cmake_minimum_required(VERSION 3.25)
project(socnav VERSION 0.1.0 LANGUAGES C CXX)

# Determinism (DESIGN.md §5): no fused multiply-add contraction, same bytes on every run.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -ffp-contract=off)

option(SOCNAV_BUILD_TESTS "Build the test suite" ON)
option(SOCNAV_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(box2d REQUIRED)
# Torch at the top level: its imported targets must be visible to every folder that links model.
find_package(Torch REQUIRED)

include(cmake/socnav_helpers.cmake)

# Libraries, bottom-up (DESIGN.md §3). Each folder owns one target (sim owns two).
add_subdirectory(common)
add_subdirectory(sim/core)
add_subdirectory(scenarios)
add_subdirectory(render)
add_subdirectory(model)
add_subdirectory(agents)
add_subdirectory(eval)
add_subdirectory(sim)

if(SOCNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python binding (after enable_testing, so its pytest run registers with ctest).
add_subdirectory(python)
