// Fuzz target: a pedestrian track CSV (agents::parse_tracks, the `tracks:` replay file of a
// scenario), then the interpolation the replay runs on every track.
#include "agents/crowd/tracks.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text = socnav::fuzz::as_text(data, size);
  socnav::fuzz::expect_input_error([&] {
    socnav::agents::Tracks tracks = socnav::agents::parse_tracks(text, "fuzz_tracks.csv");
    for (const auto& [id, samples] : tracks.by_id) {
      if (samples.empty()) throw std::logic_error("a track without samples");
      for (size_t i = 1; i < samples.size(); ++i)
        if (!(samples[i].time > samples[i - 1].time))
          throw std::logic_error("track samples not strictly increasing in time");
      socnav::sim::Vec2 p, v;
      const double t0 = samples.front().time, t1 = samples.back().time;
      for (double t : {t0, 0.5 * (t0 + t1), t1, t1 + 1.0})
        socnav::agents::track_state(samples, t, 0.1, p, v);
    }
  });
  return 0;
}
