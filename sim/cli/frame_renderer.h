#pragma once
// The renderer the CLI hands to episodes. Kept behind one function so the rest of sim/ does
// not depend on how frames are drawn.
#include <cstdint>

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
