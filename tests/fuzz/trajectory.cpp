// Fuzz target: an episode's trajectory.csv as `socnav score` / replay read it back
// (sim::parse_trajectory_csv).
#include "sim/trajectory_file.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text = socnav::fuzz::as_text(data, size);
  socnav::fuzz::expect_input_error(
      [&] { socnav::sim::parse_trajectory_csv(text, "fuzz_trajectory.csv"); });
  return 0;
}
