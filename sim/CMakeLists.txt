# sim: the step pipeline, recorder, episode runner, sweep runner and the socnav CLI.
socnav_library(sim ${CMAKE_CURRENT_SOURCE_DIR})
get_target_property(sim_sources sim SOURCES)
list(FILTER sim_sources EXCLUDE REGEX "/core/")
set_property(TARGET sim PROPERTY SOURCES ${sim_sources})
target_link_libraries(sim PUBLIC agents eval render scenarios sim_core nlohmann_json::nlohmann_json
                      PRIVATE box2d::box2d Threads::Threads SQLite::SQLite3)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(socnav ${cli_sources})
target_link_libraries(socnav PRIVATE sim CLI11::CLI11)
set_target_properties(socnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
