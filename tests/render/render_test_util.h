#pragma once
// Shared helpers of the render tests: inline scenarios, hand-placed people, id-mask statistics
// and an independent pinhole projection to compare the renderer against.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "render/ego_renderer.h"
#include "scenarios/scenario.h"
#include "sim/core/types.h"

namespace socnav::render::testing {

inline scenarios::Scenario outdoor_scenario(const std::string& map_yaml = "  surface: sidewalk\n") {
  return scenarios::load_scenario_text(
      "format: socnav/scenario@1\nname: render_test\nmap:\n" + map_yaml +
          "robot:\n  start: [0, 0, 0]\n  goal: [10, 0]\npolicy:\n  name: stop\n",
      "render_test.yaml");
}

inline sim::PersonAttributes plain_attributes() {
  sim::PersonAttributes a;
  a.height = 1.7;
  a.radius = 0.25;
  a.hat = false;
  a.bag = false;
  return a;
}

// Adds a person (id = index) at (x, y) facing `heading`, walking at `speed` along it.
inline void add_person(sim::Snapshot& s, double x, double y, double heading, double speed = 0,
                       sim::PersonAttributes a = plain_attributes(), double gait_phase = 0) {
  sim::PersonState p;
  p.id = static_cast<int>(s.people.size());
  p.position = {x, y};
  p.heading = heading;
  p.velocity = speed * sim::Vec2(std::cos(heading), std::sin(heading));
  p.gait_phase = gait_phase;
  s.people.push_back(p);
  s.attributes.push_back(a);
}

struct Mask {
  long pixels = 0;
  int min_x = 1 << 30, max_x = -1, min_y = 1 << 30, max_y = -1;
  double mean_x = 0, mean_y = 0;
  bool empty() const { return pixels == 0; }
};

// Pixels whose id is `id`; rows [row0, row1) only when given.
inline Mask mask_of(const EgoFrame& f, std::uint16_t id, int row0 = 0, int row1 = -1) {
  Mask m;
  if (row1 < 0) row1 = f.height();
  for (int y = std::max(row0, 0); y < std::min(row1, f.height()); ++y) {
    for (int x = 0; x < f.width(); ++x) {
      if (f.id_at(x, y) != id) continue;
      ++m.pixels;
      m.min_x = std::min(m.min_x, x);
      m.max_x = std::max(m.max_x, x);
      m.min_y = std::min(m.min_y, y);
      m.max_y = std::max(m.max_y, y);
      m.mean_x += x;
      m.mean_y += y;
    }
  }
  if (m.pixels) {
    m.mean_x /= m.pixels;
    m.mean_y /= m.pixels;
  }
  return m;
}

struct MeanColour {
  double r = 0, g = 0, b = 0;
  long n = 0;
};

// Mean colour of the pixels with id `id` in rows [row0, row1) and columns [col0, col1).
inline MeanColour mean_colour(const EgoFrame& f, std::uint16_t id, int row0, int row1, int col0,
                              int col1) {
  MeanColour c;
  for (int y = std::max(row0, 0); y < std::min(row1, f.height()); ++y) {
    for (int x = std::max(col0, 0); x < std::min(col1, f.width()); ++x) {
      if (f.id_at(x, y) != id) continue;
      const std::uint8_t* p = f.rgb.pixel(x, y);
      c.r += p[0];
      c.g += p[1];
      c.b += p[2];
      ++c.n;
    }
  }
  if (c.n) {
    c.r /= c.n;
    c.g /= c.n;
    c.b /= c.n;
  }
  return c;
}

// Independent pinhole model of a camera on a robot at the origin facing +x: world (x, y, z) ->
// pixel (column, row), continuous, rows down.
struct Pixel {
  double x, y;
};
inline Pixel project(const scenarios::CameraSpec& c, double x, double y, double z) {
  const double p = c.pitch, dz = z - c.mount_height;
  const double forward = x * std::cos(p) + dz * std::sin(p);
  const double right = -y;
  const double up = -x * std::sin(p) + dz * std::cos(p);
  const double tan_h = std::tan(c.hfov / 2);
  const double tan_v = tan_h * c.image_height / c.image_width;
  return {0.5 * c.image_width * (1 + right / (forward * tan_h)),
          0.5 * c.image_height * (1 - up / (forward * tan_v))};
}

}  // namespace socnav::render::testing
