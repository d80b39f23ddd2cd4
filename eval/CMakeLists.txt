# eval: episode metrics, aggregation/statistics, regression checks, policy comparison, reports.
# Plots are drawn with Cairo (Debian libcairo2-dev) and embedded in the HTML report as PNG.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
socnav_library(eval ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eval PUBLIC sim_core scenarios nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::CAIRO)
