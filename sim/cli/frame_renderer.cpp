#include "sim/cli/frame_renderer.h"

#include <cmath>

#include "render/ego_renderer.h"
#include "sim/core/rng.h"

namespace socnav::cli {

std::uint64_t frame_noise_seed(std::uint64_t noise_seed, double t) {
  // Time in microseconds: a different, reproducible noise pattern for every frame.
  return sim::mix64(noise_seed ^ static_cast<std::uint64_t>(std::llround(t * 1e6)));
}

sim::FrameRenderer default_frame_renderer(std::uint64_t noise_seed) {
  return [noise_seed](const sim::Snapshot& snapshot, const scenarios::Scenario& scenario) {
    render::EgoOptions options;
    options.noise_seed = frame_noise_seed(noise_seed, snapshot.t);
    return render::render_ego(snapshot, scenario, options).rgb;
  };
}

}  // namespace socnav::cli
