# agents: pedestrians, robot kinematics and control, the action language, planning, policies.
socnav_library(agents ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agents PUBLIC scenarios sim_core model)  # model: model-backed policies
