# eval: episode metrics, aggregation/statistics, regression checks, policy comparison, reports.
socnav_library(eval ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eval PUBLIC sim_core scenarios)
