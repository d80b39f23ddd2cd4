# sim_core: plain state types and the Box2D world wrapper, usable by every folder.
socnav_library(sim_core ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sim_core PUBLIC socnav_common Eigen3::Eigen PRIVATE box2d::box2d)
