# render: see DESIGN.md §3 for what it owns.
file(GLOB_RECURSE render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(render_sources)
  socnav_library(render ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(render PUBLIC sim_core)
endif()
