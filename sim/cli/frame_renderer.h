#pragma once
// The renderer the CLI hands to episodes. Kept behind one function so the rest of sim/ does
// not depend on how frames are drawn.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/episode.h"

namespace socnav::cli {

// Egocentric RGB frames from render/ (OSMesa). Each calling thread gets its own GL context and
// renderer (thread_local), and each renderer caches the static geometry of the maps it drew,
// so episodes can run on worker threads in parallel. `noise_seed` seeds the camera noise of
// scenarios that turn it on; each frame mixes in the snapshot time.
sim::FrameRenderer default_frame_renderer(std::uint64_t noise_seed = 0);

// The camera-noise seed default_frame_renderer uses for the frame at time t (s).
std::uint64_t frame_noise_seed(std::uint64_t noise_seed, double t);

}  // namespace socnav::cli

namespace socnav::cli {

// What `socnav run --video/--frames` writes. attach() installs an on_decision observer; finish()
// closes the files. The video shows the egocentric frame and the top-down view side by side
// (with the plan and the policy's answer), at the decision rate or, replayed from the episode
// log afterwards, at the physics rate.
class EpisodeRecorder {
 public:
  struct Options {
    std::string video_path;   // empty: no video
    std::string frames_dir;   // empty: no PNG frames; else DIR/decision_NNNN_tT.TT.png
    bool physics_rate = false;
    std::uint64_t noise_seed = 0;
  };
  explicit EpisodeRecorder(Options options);
  ~EpisodeRecorder();
  bool active() const { return !options_.video_path.empty() || !options_.frames_dir.empty(); }
  void attach(sim::RunOptions& run_options, const scenarios::Scenario& scenario);
  void finish(const sim::EpisodeResult& result, const scenarios::Scenario& scenario);
  long video_frames() const;

 private:
  struct DecisionOverlay {
    double t = 0;
    std::string text;
    std::vector<sim::Pose2> plan;
  };
  void add_video_frame(const sim::Image& ego, const sim::Snapshot& snapshot,
                       const scenarios::Scenario& scenario, const DecisionOverlay& overlay);

  Options options_;
  std::vector<DecisionOverlay> decisions_;
  long decision_index_ = 0;
  struct Video;
  std::unique_ptr<Video> video_;
};

}  // namespace socnav::cli
