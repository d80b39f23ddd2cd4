// Fuzz target: a checkpoint's config.json as load_checkpoint reads it (model::read_json_file,
// parse_vlm_config with its range checks and validate()), then the tensor list the config
// implies (model::expected_tensors), which is checked against the weights before anything is
// allocated: its shapes must stay sane for any config that parses.
#include "model/checkpoint.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  socnav::fuzz::MemFile file(data, size);
  socnav::fuzz::expect_input_error([&] {
    nlohmann::json j = socnav::model::read_json_file(file.path());
    socnav::model::VlmConfig config = socnav::model::parse_vlm_config(j, file.path());
    for (const auto& t : socnav::model::expected_tensors(config))
      for (int64_t d : t.shape)
        if (d < 0) throw std::logic_error("negative dimension in expected tensor " + t.name);
    socnav::model::to_json(config).dump();
  });
  return 0;
}
