# One GoogleTest executable per folder under tests/ (tests/unit -> test_unit, tests/crowd ->
# test_crowd, ...), so one area's compile error never hides another's results.
# Benchmarks live in tests/bench/ and are not run by ctest.
find_package(GTest REQUIRED)

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(area ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR area STREQUAL "bench" OR area STREQUAL "data" OR
     area STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${area} ${sources})
  target_link_libraries(test_${area} PRIVATE sim agents_model render GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(test_${area} PRIVATE
    SOCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SOCNAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # One ctest entry per executable, not per test case: every test process loads libtorch,
  # OpenCV and OSMesa (~300 shared libraries, seconds to start), so hundreds of discovered
  # cases would spend more time starting than testing. gtest still reports each case.
  add_test(NAME test_${area} COMMAND test_${area} --gtest_brief=1
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_${area} PROPERTIES TIMEOUT 1200)
endforeach()

# socnav slurm on a real single-node Slurm (slurm-wlm + munge, started under a temp folder; needs
# root and scripts/install-deps). A script, not a gtest: it drives daemons and the CLI only.
add_test(NAME test_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh
         $<TARGET_FILE:socnav>)
set_tests_properties(test_slurm PROPERTIES TIMEOUT 300)

# Fuzz targets (their own main, no gtest): test_fuzz_smoke here, libFuzzer binaries in `make fuzz`.
add_subdirectory(fuzz)

if(SOCNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
