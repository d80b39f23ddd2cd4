# model: see DESIGN.md §3 for what it owns.
file(GLOB_RECURSE model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(model_sources)
  socnav_library(model ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(model PUBLIC sim_core)
endif()
