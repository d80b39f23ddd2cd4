# agents: pedestrians, robot kinematics and control, the action language, planning, policies.
socnav_library(agents ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agents PUBLIC scenarios sim_core model)  # model: model-backed policies

# OMPL 1.5 (Debian libompl-dev; its CMake config links Boost serialization/filesystem/system,
# which need the -dev packages: DESIGN.md §6). Kept PRIVATE: only agents/planning includes it.
find_package(ompl REQUIRED)
target_include_directories(agents SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(agents PRIVATE ${OMPL_LIBRARIES})
