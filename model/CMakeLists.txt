# model: the E-SocialNav VLM in libtorch (DESIGN.md §3). Every .cpp under model/ is globbed into
# one static library (adding a file needs no edit here).
#
# Torch (Debian libtorch-dev 1.13.1, CPU) is linked PUBLIC only so that code inside the model
# area (tests/model, model/train) can include <torch/torch.h>; headers used outside model/
# (model/esocialnav.h, the bench API) stay torch-free through pimpl, so agents/ and sim/ never
# compile torch headers. Include torch in as few .cpp files as possible: it compiles slowly.
find_package(Torch REQUIRED)

file(GLOB_RECURSE model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(model_sources)
  socnav_library(model ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(model PUBLIC sim_core nlohmann_json::nlohmann_json torch
                        PRIVATE Threads::Threads)
  # PNG frames of exported datasets and YAML training configs (model/train/, issue 9).
  find_package(PNG REQUIRED)
  target_link_libraries(model PRIVATE PNG::PNG yaml-cpp)
  # io (model/tokenizer*, model/http*): GPT-2 pre-tokeniser regex (PCRE2, UTF + Unicode
  # properties), SentencePiece models, cpp-httplib for `socnav serve` and the API client, and
  # OpenCV's codecs for the PNG frames that cross HTTP.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SOCNAV_MODEL_IO REQUIRED IMPORTED_TARGET libpcre2-8 cpp-httplib)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  target_link_libraries(model PRIVATE PkgConfig::SOCNAV_MODEL_IO opencv_core opencv_imgcodecs)
  target_include_directories(model PRIVATE ${OpenCV_INCLUDE_DIRS})
  # SentencePiece lives in its own dlmopen()ed module: libsentencepiece embeds a protobuf-lite
  # copy that crashes any process also loading libtorch's libprotobuf (spm_shim.h).
  get_target_property(model_io_sources model SOURCES)
  list(FILTER model_io_sources EXCLUDE REGEX "/tokenizer_spm_shim/")
  set_property(TARGET model PROPERTY SOURCES ${model_io_sources})
  pkg_check_modules(SOCNAV_SENTENCEPIECE REQUIRED IMPORTED_TARGET sentencepiece)
  add_library(socnav_sentencepiece MODULE tokenizer_spm_shim/spm_shim.cpp)
  target_include_directories(socnav_sentencepiece PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(socnav_sentencepiece PRIVATE PkgConfig::SOCNAV_SENTENCEPIECE)
  set_target_properties(socnav_sentencepiece PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_dependencies(model socnav_sentencepiece)
  set_source_files_properties(tokenizer_sentencepiece.cpp PROPERTIES COMPILE_DEFINITIONS
                              "SOCNAV_SPM_SHIM_PATH=\"$<TARGET_FILE:socnav_sentencepiece>\"")
  target_link_libraries(model PRIVATE ${CMAKE_DL_LIBS})
  # Where the embedded default weights live (model/weights/esocialnav-tiny/): resolved from the
  # source tree; SOCNAV_MODEL_DIR in the environment overrides it at run time.
  target_compile_definitions(model PRIVATE SOCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
