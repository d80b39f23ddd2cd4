# Fuzz targets (issue 14): one file per loader, each defining LLVMFuzzerTestOneInput.
#
# Two ways in:
#  - from tests/CMakeLists.txt (the normal GCC build): test_fuzz_smoke, every target renamed to
#    socnav_fuzz_<target> and driven by smoke_main.cpp over its seeds plus seeded mutations;
#    ctest runs it with `make test`.
#  - as its own project (`make fuzz`: cmake -S tests/fuzz -B build-fuzz with clang): one
#    libFuzzer binary per target, fuzz_<target>, compiled with -fsanitize=fuzzer,address,undefined
#    from only the loader sources each needs (not the whole tree), so it builds in minutes.
set(SOCNAV_FUZZ_TARGETS scenario suite tracks trajectory safetensors config tokenizer action http)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(socnav_fuzz LANGUAGES C CXX)
  get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "the libFuzzer build needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Instrument everything compiled here; libFuzzer's main only in the executables.
  set(SOCNAV_SANITIZERS "address,undefined" CACHE STRING "sanitizers beside fuzzer")
  add_compile_options(-g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,${SOCNAV_SANITIZERS}
                      -fno-sanitize-recover=all -ffp-contract=off)
  add_link_options(-fsanitize=${SOCNAV_SANITIZERS})
  add_compile_definitions(SOCNAV_SOURCE_DIR="${root}" SOCNAV_BINARY_DIR="${CMAKE_BINARY_DIR}")
  include_directories(${root})

  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json REQUIRED)
  find_package(box2d REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FUZZ_PCRE2 REQUIRED IMPORTED_TARGET libpcre2-8)

  file(GLOB core_sources ${root}/common/*.cpp ${root}/sim/core/*.cpp)
  add_library(fuzz_core STATIC ${core_sources})
  target_link_libraries(fuzz_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE box2d::box2d yaml-cpp)
  file(GLOB scenario_sources ${root}/scenarios/*.cpp)
  add_library(fuzz_scenarios STATIC ${scenario_sources})
  target_link_libraries(fuzz_scenarios PUBLIC fuzz_core PRIVATE yaml-cpp)
  add_library(fuzz_model_io STATIC ${root}/model/config.cpp ${root}/model/checkpoint.cpp
              ${root}/model/text_file.cpp)
  target_link_libraries(fuzz_model_io PUBLIC fuzz_core)

  set(extra_scenario fuzz_scenarios)
  set(extra_suite fuzz_scenarios)
  set(extra_tracks ${root}/agents/crowd/tracks.cpp)
  set(extra_trajectory ${root}/sim/trajectory_file.cpp ${root}/eval/metric_context.cpp)
  set(extra_safetensors ${root}/model/safetensors.cpp fuzz_model_io)
  set(extra_config fuzz_model_io)
  set(extra_tokenizer ${root}/model/tokenizer.cpp ${root}/model/tokenizer_bpe.cpp
      ${root}/model/tokenizer_sentencepiece.cpp ${root}/model/text_file.cpp PkgConfig::FUZZ_PCRE2
      ${CMAKE_DL_LIBS})
  set(extra_action ${root}/agents/action.cpp)
  set(extra_http ${root}/model/http_request.cpp)
  # The SentencePiece shim is never loaded here (tokenizer.json only).
  set_source_files_properties(${root}/model/tokenizer_sentencepiece.cpp PROPERTIES
                              COMPILE_DEFINITIONS "SOCNAV_SPM_SHIM_PATH=\"/nonexistent\"")

  foreach(t ${SOCNAV_FUZZ_TARGETS})
    set(sources ${t}.cpp)
    set(libs fuzz_core)
    foreach(x ${extra_${t}})
      if(x MATCHES "\\.cpp$")
        list(APPEND sources ${x})
      else()
        list(APPEND libs ${x})
      endif()
    endforeach()
    add_executable(fuzz_${t} ${sources})
    target_link_libraries(fuzz_${t} PRIVATE ${libs})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
  # Weights need ATen (libtorch is not instrumented; its allocations are still tracked).
  find_package(Torch REQUIRED)
  target_link_libraries(fuzz_safetensors PRIVATE torch)
  return()
endif()

# Normal build: one smoke executable over every target.
set(smoke_sources ${CMAKE_CURRENT_SOURCE_DIR}/smoke_main.cpp)
set(target_list "")
foreach(t ${SOCNAV_FUZZ_TARGETS})
  list(APPEND smoke_sources ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp PROPERTIES
                              COMPILE_DEFINITIONS "LLVMFuzzerTestOneInput=socnav_fuzz_${t}")
  string(APPEND target_list "X(${t})")
endforeach()
add_executable(test_fuzz_smoke ${smoke_sources})
target_link_libraries(test_fuzz_smoke PRIVATE sim model)  # model: the safetensors target
target_compile_definitions(test_fuzz_smoke PRIVATE "SOCNAV_FUZZ_TARGET_LIST=${target_list}"
  SOCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SOCNAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_test(NAME test_fuzz_smoke COMMAND test_fuzz_smoke WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(test_fuzz_smoke PROPERTIES TIMEOUT 300)
