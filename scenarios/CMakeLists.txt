# scenarios: spec types, YAML loading/validation, the scenario library, suites and sweep specs.
socnav_library(scenarios ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scenarios PUBLIC sim_core PRIVATE yaml-cpp)
