#pragma once
// The robot's egocentric camera frame: what the E-SocialNav model sees. Draws the map (ground
// surfaces, walls, doors, obstacles, sky or ceiling) and the people as articulated figures with
// OpenGL (through GlContext), and optionally returns a depth image and a per-pixel instance id
// image for dataset labels ("which people are visible") and tests.
//
// Deterministic: the same snapshot, scenario and options give byte-identical outputs, on any
// thread. Camera noise (CameraSpec::noise) is seeded by EgoOptions::noise_seed.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "render/scene_geometry.h"
#include "scenarios/scenario.h"
#include "common/image.h"
#include "sim/core/types.h"

namespace socnav::render {

struct EgoOptions {
  bool depth = false;  // fill EgoFrame::depth
  bool ids = false;    // fill EgoFrame::ids
  // Seed of the sensor noise and exposure jitter; used only when the camera has noise on.
  std::uint64_t noise_seed = 0;
  // Camera to use instead of scenario.robot.camera (null: the scenario's).
  const scenarios::CameraSpec* camera = nullptr;
};

struct EgoFrame {
  Image rgb;                  // (H x W x 3), rows top to bottom
  std::vector<float> depth;        // (H x W) m along the optical axis; +inf where nothing (sky)
  std::vector<std::uint16_t> ids;  // (H x W) kBackgroundId, kPersonIdBase + person id, kWallIdBase + i, ...

  int width() const { return rgb.width; }
  int height() const { return rgb.height; }
  float depth_at(int x, int y) const { return depth[static_cast<size_t>(y) * rgb.width + x]; }
  std::uint16_t id_at(int x, int y) const { return ids[static_cast<size_t>(y) * rgb.width + x]; }
};

// Person id shown by an id-image value, or -1 when the pixel is not a person.
inline int person_of(std::uint16_t id) {
  return id >= kPersonIdBase && id < kWallIdBase ? id - kPersonIdBase : -1;
}

// One renderer owns one GL context: create and use it on one thread. It caches the static scene
// of the last few maps it drew, so a closed-loop episode uploads its map once.
class EgoRenderer {
 public:
  EgoRenderer();  // throws std::runtime_error when no GL context can be made
  ~EgoRenderer();
  EgoRenderer(const EgoRenderer&) = delete;
  EgoRenderer& operator=(const EgoRenderer&) = delete;

  // Throws std::length_error for a person id above kMaxPersonId.
  EgoFrame render(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                  const EgoOptions& options = {});
  // "OSMesa <GL version> <renderer>".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Renders with this thread's renderer (thread_local, created on first use): one GL context per
// worker thread, safe to call from many threads at once.
EgoFrame render_ego(const sim::Snapshot& snapshot, const scenarios::Scenario& scenario,
                    const EgoOptions& options = {});
EgoRenderer& thread_renderer();

}  // namespace socnav::render
