# model: the E-SocialNav VLM in libtorch (DESIGN.md §3), as two static libraries:
#
#   model_io  the torch-free part: tokenizers, chat template, checkpoint/config reading, the HTTP
#             client/server, training examples and PNG frames. The `socnav` CLI, agents/ (the
#             openai-compatible policy) and sim/ (the dataset exporter) link only this, so they
#             start without libtorch (issue 16, docs/startup.md).
#   model     everything else (every other .cpp under model/, globbed: a new file lands here, on
#             the torch side, unless listed below). Linked by socnav-model, the Python module and
#             the tests; torch is PUBLIC so code inside the model area (tests/model, model/train)
#             can include <torch/torch.h>. Headers used outside model/ (model/esocialnav.h, the
#             bench API) stay torch-free through pimpl. Include torch in as few .cpp files as
#             possible: it compiles slowly.
find_package(Torch REQUIRED)

set(model_io_names chat_template checkpoint config http_client http_codec http_request http_server
    text_file tokenizer tokenizer_bpe tokenizer_sentencepiece tokenizer_trainer train/examples
    train/png_image train/train_config)
set(model_io_sources)
foreach(name ${model_io_names})
  list(APPEND model_io_sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
endforeach()
add_library(model_io STATIC ${model_io_sources})
target_include_directories(model_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(model_io PUBLIC socnav_common nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
# PNG frames of exported datasets and YAML training configs (model/train/, issue 9).
find_package(PNG REQUIRED)
target_link_libraries(model_io PRIVATE PNG::PNG yaml-cpp)
# GPT-2 pre-tokeniser regex (PCRE2, UTF + Unicode properties), cpp-httplib for `socnav serve` and
# the API client, and libjpeg for the JPEG frames that cross HTTP (PNG: libpng above). Not
# OpenCV's codecs: Debian's imgcodecs loads GDAL and 140 libraries, 230 ms at every start.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SOCNAV_MODEL_IO REQUIRED IMPORTED_TARGET libpcre2-8 cpp-httplib)
find_package(JPEG REQUIRED)
target_link_libraries(model_io PRIVATE PkgConfig::SOCNAV_MODEL_IO JPEG::JPEG)
# SentencePiece lives in its own dlmopen()ed module: libsentencepiece embeds a protobuf-lite
# copy that crashes any process also loading libtorch's libprotobuf (spm_shim.h).
pkg_check_modules(SOCNAV_SENTENCEPIECE REQUIRED IMPORTED_TARGET sentencepiece)
add_library(socnav_sentencepiece MODULE tokenizer_spm_shim/spm_shim.cpp)
target_include_directories(socnav_sentencepiece PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(socnav_sentencepiece PRIVATE PkgConfig::SOCNAV_SENTENCEPIECE)
set_target_properties(socnav_sentencepiece PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(model_io socnav_sentencepiece)
set_source_files_properties(tokenizer_sentencepiece.cpp PROPERTIES COMPILE_DEFINITIONS
                            "SOCNAV_SPM_SHIM_PATH=\"$<TARGET_FILE:socnav_sentencepiece>\"")
target_link_libraries(model_io PRIVATE ${CMAKE_DL_LIBS})

file(GLOB_RECURSE model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER model_sources EXCLUDE REGEX "/tokenizer_spm_shim/")
list(REMOVE_ITEM model_sources ${model_io_sources})
add_library(model STATIC ${model_sources})
target_include_directories(model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(model PUBLIC model_io socnav_common nlohmann_json::nlohmann_json torch
                      PRIVATE Threads::Threads PNG::PNG yaml-cpp ${CMAKE_DL_LIBS})
# Where the embedded default weights live (model/weights/esocialnav-tiny/): resolved from the
# source tree; SOCNAV_MODEL_DIR in the environment overrides it at run time.
target_compile_definitions(model PRIVATE SOCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
