# sim: the step pipeline, recorder, episode runner, sweep runner and the socnav CLI.
socnav_library(sim ${CMAKE_CURRENT_SOURCE_DIR})
get_target_property(sim_sources sim SOURCES)
list(FILTER sim_sources EXCLUDE REGEX "/core/")
set_property(TARGET sim PROPERTY SOURCES ${sim_sources})
target_link_libraries(sim PUBLIC agents eval scenarios sim_core nlohmann_json::nlohmann_json
                      PRIVATE box2d::box2d Threads::Threads SQLite::SQLite3)

# Two executables from one set of commands (docs/startup.md):
#   socnav        every command that needs neither the model nor the renderer: no libtorch, no
#                 OSMesa, no OpenCV, so it starts in milliseconds.
#   socnav-model  the same commands plus those below (the model's, and those that draw frames),
#                 the esocialnav policy and the renderer. socnav execs it, with the same argv, for
#                 one of those commands or a run/sweep that needs a model or camera frames
#                 (sim/cli/model_handoff.h). It is looked up next to socnav.
set(model_cli_names cmd_ask cmd_bench_model cmd_bench_render cmd_dataset cmd_eval_model cmd_render
    cmd_serve cmd_train frame_renderer)
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
set(model_cli_sources)
foreach(name ${model_cli_names})
  list(APPEND model_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}.cpp)
endforeach()
list(REMOVE_ITEM cli_sources ${model_cli_sources} ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
# Compiled once for both executables; OBJECT so every command's static registrar is linked.
add_library(socnav_cli OBJECT ${cli_sources})
target_link_libraries(socnav_cli PUBLIC sim CLI11::CLI11)

add_executable(socnav cli/main.cpp)
target_link_libraries(socnav PRIVATE socnav_cli)
add_executable(socnav-model cli/main.cpp ${model_cli_sources})
target_link_libraries(socnav-model PRIVATE socnav_cli agents_model render)
set_target_properties(socnav socnav-model PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS socnav socnav-model RUNTIME DESTINATION bin)
