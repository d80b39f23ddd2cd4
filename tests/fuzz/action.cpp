// Fuzz target: the action language (agents::parse_action). Unparseable text is a status, never
// an exception, so nothing may escape; an answer parsed as an action must survive its own
// canonical sentence (format_action) unchanged.
#include "agents/action.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text = socnav::fuzz::as_text(data, size);
  socnav::agents::ParseResult r = socnav::agents::parse_action(text);
  if (r.ok) {
    const std::string sentence = socnav::agents::format_action(r.action);
    socnav::agents::ParseResult again = socnav::agents::parse_action(sentence);
    if (!again.ok ||
        again.action.maneuver != r.action.maneuver || again.action.speed != r.action.speed)
      throw std::logic_error("format_action/parse_action do not round-trip: " + sentence);
  }
  return 0;
}
