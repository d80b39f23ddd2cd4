# socnav_common: the generic pieces every area uses and none owns: InputError/SourceLocation (one
# located error line), Image (8-bit RGB), Rng (the same numbers on every platform), the UTF-8
# check and escape, reading outside files and the limits of a YAML document. Includes nothing of
# sim/, model/ or agents/, so the model libraries and the simulator share it without depending on
# each other.
socnav_library(socnav_common ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(socnav_common PRIVATE yaml-cpp)
