// Fuzz target: a safetensors file (model::SafetensorsFile::open: header length, JSON header,
// duplicate names, dtypes, shapes, offsets), then every tensor as the loader takes it (a view of
// the mapping, or a copy when misaligned) and the non-finite scan run on weights.
#include "model/safetensors.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  socnav::fuzz::MemFile file(data, size);
  socnav::fuzz::expect_input_error([&] {
    auto st = socnav::model::SafetensorsFile::open(file.path());
    for (const std::string& name : st->names()) {
      torch::Tensor t = st->tensor(name);
      if (t.sizes().vec() != st->shape(name)) throw std::logic_error("shape mismatch: " + name);
      socnav::model::count_non_finite(t);
    }
  });
  return 0;
}
