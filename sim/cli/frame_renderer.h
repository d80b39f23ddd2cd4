#pragma once
// The renderer the CLI hands to episodes, and what `socnav run --video/--frames` writes. Both
// are in frame_renderer.cpp, which links render/ (OSMesa and OpenCV: about 100 ms and 60 MB to
// load) and is built into socnav-model and the Python module only. `socnav` hands every command
// that draws a frame to socnav-model before drawing one (model_handoff.h); code built into both
// executables reaches the renderer through linked_renderer().
#include <cstdint>
#include <memory>
#include <string>

#include "sim/episode.h"

namespace socnav::cli {

// What `socnav run --video/--frames` writes. attach() installs an on_decision observer; finish()
// closes the files. The video shows the egocentric frame and the top-down view side by side
// (with the plan and the policy's answer), at the decision rate or, replayed from the episode
// log afterwards, at the physics rate.
class EpisodeRecorder {
 public:
  struct Options {
    std::string video_path;  // empty: no video
    std::string frames_dir;  // empty: no PNG frames; else DIR/decision_NNNN_tT.TT.png
    bool physics_rate = false;
    std::uint64_t noise_seed = 0;
  };
  virtual ~EpisodeRecorder() = default;
  virtual void attach(sim::RunOptions& run_options, const scenarios::Scenario& scenario) = 0;
  virtual void finish(const sim::EpisodeResult& result, const scenarios::Scenario& scenario) = 0;
};

// The renderer as this program links it.
struct RendererLink {
  // Egocentric RGB frames from render/ (OSMesa). Each calling thread gets its own GL context
  // and renderer (thread_local), and each renderer caches the static geometry of the maps it
  // drew, so episodes can run on worker threads in parallel. `noise_seed` seeds the camera
  // noise of scenarios that turn it on; each frame mixes in the snapshot time.
  sim::FrameRenderer (*frame_renderer)(std::uint64_t noise_seed);
  std::unique_ptr<EpisodeRecorder> (*recorder)(EpisodeRecorder::Options options);
};
// Null in socnav; set before main() where frame_renderer.cpp is linked.
const RendererLink* linked_renderer();
void set_linked_renderer(const RendererLink* link);

// Only where frame_renderer.cpp is linked (the commands built into socnav-model alone, python/):
sim::FrameRenderer default_frame_renderer(std::uint64_t noise_seed = 0);
// The camera-noise seed default_frame_renderer uses for the frame at time t (s).
std::uint64_t frame_noise_seed(std::uint64_t noise_seed, double t);

}  // namespace socnav::cli
