# socnav_common: the generic pieces every area uses and none owns: InputError/SourceLocation (one
# located error line), Image (8-bit RGB), Rng (the same numbers on every platform), the UTF-8
# check and escape, and reading outside files. Includes nothing of sim/, model/ or agents/, so
# the model libraries and the simulator share it without depending on each other.
socnav_library(socnav_common ${CMAKE_CURRENT_SOURCE_DIR})
