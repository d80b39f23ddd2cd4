# agents: pedestrians, robot kinematics and control, the action language, planning, policies.
# Torch-free: the model-backed policy (esocialnav_policy.cpp) is its own target, agents_model.
socnav_library(agents ${CMAKE_CURRENT_SOURCE_DIR})
get_target_property(agents_sources agents SOURCES)
list(FILTER agents_sources EXCLUDE REGEX "/esocialnav_policy\\.cpp$")
set_property(TARGET agents PROPERTY SOURCES ${agents_sources})
target_link_libraries(agents PUBLIC scenarios sim_core model_io)  # model_io: openai-compatible

# OMPL 1.5 (Debian libompl-dev; its CMake config links Boost serialization/filesystem/system,
# which need the -dev packages: DESIGN.md §6). Kept PRIVATE: only agents/planning includes it.
find_package(ompl REQUIRED)
target_include_directories(agents SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(agents PRIVATE ${OMPL_LIBRARIES})

# The esocialnav policy, which pulls in libtorch through model. An OBJECT library so that its
# static initialiser (set_model_policy_maker, agents/policies/model_policies.h) is linked into
# every program that links agents_model directly: socnav-model, the Python module, the tests.
add_library(agents_model OBJECT policies/esocialnav_policy.cpp)
target_link_libraries(agents_model PUBLIC agents model)
