// Fuzz target: a scenario YAML as `socnav run` reads it (scenarios::load_scenario_text: YAML
// parse with its depth and alias caps, extends: resolution, validation). The text poses as
// scenarios/canonical/fuzz.yaml, so an `extends:` resolves against the real library.
#include "scenarios/scenario.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text = socnav::fuzz::as_text(data, size);
  socnav::fuzz::expect_input_error([&] {
    socnav::scenarios::Scenario s = socnav::scenarios::load_scenario_text(
        text, SOCNAV_SOURCE_DIR "/scenarios/canonical/fuzz.yaml");
    // What validate/run do next with a loaded scenario: its canonical YAML round-trips.
    socnav::scenarios::to_yaml(socnav::scenarios::scenario_to_value(s));
  });
  return 0;
}
