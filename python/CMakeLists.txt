# python/: the `socnav` Python module (pybind11, Debian's pybind11-dev), a thin layer over the
# libraries (DESIGN.md §3). Built into build/python/socnav/ (the compiled _socnav module next to
# the pure-Python __init__.py), so `PYTHONPATH=build/python python3 -c "import socnav"` works;
# `cmake --install` puts the package into SOCNAV_PYTHON_INSTALL_DIR. docs/python.md.
#
# Debian's interpreter, not whichever python3 comes first on PATH (DESIGN.md §6).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(WARNING "pybind11-dev or python3-dev missing (scripts/install-deps): no Python module")
  return()
endif()

set(socnav_py_dir ${PROJECT_BINARY_DIR}/python/socnav)
# One binding file plus the CLI's frame renderer (the same egocentric frames as `socnav run`).
pybind11_add_module(socnav_python MODULE NO_EXTRAS socnav_module.cpp
                    ${PROJECT_SOURCE_DIR}/sim/cli/frame_renderer.cpp
                    ${PROJECT_SOURCE_DIR}/sim/cli/renderer_link.cpp)
target_link_libraries(socnav_python PRIVATE sim agents_model render)  # agents_model: the esocialnav policy
set_target_properties(socnav_python PROPERTIES OUTPUT_NAME _socnav
                      LIBRARY_OUTPUT_DIRECTORY ${socnav_py_dir})
# The pure-Python part is copied next to the module on every build.
file(GLOB socnav_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/socnav/*.py)
add_custom_command(TARGET socnav_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${socnav_py_sources} ${socnav_py_dir}/
                   VERBATIM)
# Part of the default build (`make build`, `make test`).
add_custom_target(python ALL DEPENDS socnav_python)

set(SOCNAV_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the socnav package (relative to the prefix or absolute)")
install(TARGETS socnav_python LIBRARY DESTINATION ${SOCNAV_PYTHON_INSTALL_DIR}/socnav)
install(FILES ${socnav_py_sources} DESTINATION ${SOCNAV_PYTHON_INSTALL_DIR}/socnav)

if(SOCNAV_BUILD_TESTS)
  # pytest (python3-pytest) over python/tests and docs/python.md's example, through ctest.
  add_test(NAME test_python
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_python PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SOCNAV_BINARY_DIR=${PROJECT_BINARY_DIR};SOCNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
