# render: see DESIGN.md §3 for what it owns. OSMesa gives the headless GL context (only
# gl_context.cpp includes it); OpenCV draws the top-down view and writes PNG and MP4.
file(GLOB_RECURSE render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(render_sources)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  socnav_library(render ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(render PUBLIC sim_core scenarios PRIVATE PkgConfig::OSMESA
                        opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
  target_include_directories(render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
