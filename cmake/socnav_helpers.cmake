# socnav_library(NAME DIR) builds one static library from every .cpp under DIR (sim/cli/
# excluded), so adding a source file never needs a CMake edit. The public include root is the
# repository root: code includes "agents/action.h", "sim/core/types.h", ...
function(socnav_library name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/cli/")
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()
