#include "sim/cli/frame_renderer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/rng.h"
#include "render/ego_renderer.h"
#include "render/image_io.h"
#include "render/topdown.h"

namespace socnav::cli {

std::uint64_t frame_noise_seed(std::uint64_t noise_seed, double t) {
  // Time in microseconds: a different, reproducible noise pattern for every frame.
  return mix64(noise_seed ^ static_cast<std::uint64_t>(std::llround(t * 1e6)));
}

sim::FrameRenderer default_frame_renderer(std::uint64_t noise_seed) {
  return [noise_seed](const sim::Snapshot& snapshot, const scenarios::Scenario& scenario) {
    render::EgoOptions options;
    options.noise_seed = frame_noise_seed(noise_seed, snapshot.t);
    return render::render_ego(snapshot, scenario, options).rgb;
  };
}

namespace {

class VideoAndFramesRecorder final : public EpisodeRecorder {
 public:
  explicit VideoAndFramesRecorder(Options options) : options_(std::move(options)) {}
  void attach(sim::RunOptions& run_options, const scenarios::Scenario& scenario) override;
  void finish(const sim::EpisodeResult& result, const scenarios::Scenario& scenario) override;

 private:
  struct DecisionOverlay {
    double t = 0;
    std::string text;
    std::vector<sim::Pose2> plan;
  };
  bool active() const { return !options_.video_path.empty() || !options_.frames_dir.empty(); }
  void add_video_frame(const Image& ego, const sim::Snapshot& snapshot,
                       const scenarios::Scenario& scenario, const DecisionOverlay& overlay);

  Options options_;
  std::vector<DecisionOverlay> decisions_;
  long decision_index_ = 0;
  std::unique_ptr<render::VideoWriter> video_;
};

void VideoAndFramesRecorder::attach(sim::RunOptions& run_options,
                                    const scenarios::Scenario& scenario) {
  if (!active()) return;
  namespace fs = std::filesystem;
  if (!options_.frames_dir.empty()) fs::create_directories(options_.frames_dir);
  if (!options_.video_path.empty()) {
    fs::path parent = fs::path(options_.video_path).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    const double fps =
        options_.physics_rate ? 1.0 / scenario.physics_dt : 1.0 / scenario.decision_period;
    video_ = std::make_unique<render::VideoWriter>(options_.video_path, fps);
  }
  const std::uint64_t seed = options_.noise_seed;
  run_options.on_decision = [this, &scenario, seed](
                                const sim::Snapshot& snapshot, const agents::Decision& decision,
                                const agents::Trajectory& trajectory, const Image& frame) {
    DecisionOverlay overlay;
    overlay.t = snapshot.t;
    overlay.text = decision.text;
    for (const auto& p : trajectory.points) overlay.plan.push_back(p.pose);
    // The policy saw `frame` when it needed one; otherwise draw it now.
    const Image ego = frame.empty() ? default_frame_renderer(seed)(snapshot, scenario) : frame;
    if (!options_.frames_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "/decision_%04ld_t%.2f.png", decision_index_, snapshot.t);
      render::write_png(options_.frames_dir + name, ego);
    }
    if (video_ && !options_.physics_rate) add_video_frame(ego, snapshot, scenario, overlay);
    decisions_.push_back(std::move(overlay));
    ++decision_index_;
  };
}

void VideoAndFramesRecorder::add_video_frame(const Image& ego, const sim::Snapshot& snapshot,
                                             const scenarios::Scenario& scenario,
                                             const DecisionOverlay& overlay) {
  render::TopDownOptions td;
  td.size = ego.height;
  Image top = render::render_topdown(snapshot, scenario, {overlay.plan, overlay.text}, td);
  video_->add(render::side_by_side(ego, top));
}

void VideoAndFramesRecorder::finish(const sim::EpisodeResult& result,
                                    const scenarios::Scenario& scenario) {
  if (video_ && options_.physics_rate) {
    // Replay the log: every physics step, with the latest decision made at or before it.
    size_t next = 0;
    const DecisionOverlay none;
    sim::Snapshot snapshot;
    snapshot.attributes = result.log.attributes;
    for (const auto& step : result.log.steps) {
      while (next < decisions_.size() && decisions_[next].t <= step.t + 1e-9) ++next;
      snapshot.t = step.t;
      snapshot.robot = step.robot;
      snapshot.people = step.people;
      const Image ego = default_frame_renderer(options_.noise_seed)(snapshot, scenario);
      add_video_frame(ego, snapshot, scenario, next > 0 ? decisions_[next - 1] : none);
    }
  }
  if (video_) video_->close();
}

const RendererLink kRendererLink = {
    &default_frame_renderer,
    [](EpisodeRecorder::Options options) -> std::unique_ptr<EpisodeRecorder> {
      return std::make_unique<VideoAndFramesRecorder>(std::move(options));
    }};
[[maybe_unused]] const bool kLinked = (set_linked_renderer(&kRendererLink), true);

}  // namespace

}  // namespace socnav::cli
