#include "render/ground_textures.h"

#include <algorithm>
#include <cmath>

#include "common/rng.h"

namespace socnav::render {
namespace {

// Hash of a lattice point to [0, 1).
double lattice(int x, int y, int salt) {
  std::uint64_t h = mix64((static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) ^
                               static_cast<std::uint32_t>(y) ^
                               (static_cast<std::uint64_t>(salt) << 48));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Value noise in [0, 1) that tiles every `cells` lattice cells over the unit square.
double tiled_noise(double u, double v, int cells, int salt) {
  double x = u * cells, y = v * cells;
  int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  double fx = x - x0, fy = y - y0;
  auto wrap = [cells](int i) { return ((i % cells) + cells) % cells; };
  auto at = [&](int i, int j) { return lattice(wrap(i), wrap(j), salt); };
  double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  double a = at(x0, y0) + sx * (at(x0 + 1, y0) - at(x0, y0));
  double b = at(x0, y0 + 1) + sx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
  return a + sy * (b - a);
}

// Two octaves of grain, mean ~0.5.
double grain(double u, double v, int coarse, int fine, int salt) {
  return 0.5 * tiled_noise(u, v, coarse, salt) + 0.5 * tiled_noise(u, v, fine, salt + 1);
}

// 1 inside a joint line of `width` (fraction of the tile) at the tile edges and its middle.
bool joint(double t, double width) {
  double f = std::fmod(t * 2.0, 1.0);
  return f < width || f > 1.0 - width;
}

struct Colour {
  double r, g, b;
};

Colour surface_texel(sim::Surface s, double u, double v) {
  switch (s) {
    case sim::Surface::kSidewalk: {
      int slab = (u < 0.5 ? 0 : 1) + (v < 0.5 ? 0 : 2);
      double k = 0.92 + 0.07 * lattice(slab, 0, 3) + 0.10 * (grain(u, v, 16, 128, 10) - 0.5);
      if (joint(u, 0.006) || joint(v, 0.006)) k *= 0.62;
      return {0.71 * k, 0.70 * k, 0.67 * k};
    }
    case sim::Surface::kRoad: {
      double k = 0.85 + 0.3 * (grain(u, v, 32, 256, 20) - 0.5) + 0.1 * (tiled_noise(u, v, 4, 22) - 0.5);
      if (lattice(static_cast<int>(u * 256), static_cast<int>(v * 256), 23) > 0.985) k *= 1.5;
      return {0.27 * k, 0.28 * k, 0.29 * k};
    }
    case sim::Surface::kGrass: {
      double blotch = tiled_noise(u, v, 4, 30);
      double k = 0.8 + 0.4 * grain(u, v, 32, 256, 31);
      return {(0.23 + 0.12 * blotch) * k, (0.39 + 0.11 * blotch) * k, (0.14 + 0.06 * blotch) * k};
    }
    case sim::Surface::kIndoor: {
      int tile = (u < 0.5 ? 0 : 1) + (v < 0.5 ? 0 : 2);
      double k = 0.95 + 0.05 * lattice(tile, 1, 40) + 0.05 * (grain(u, v, 16, 128, 41) - 0.5);
      if (joint(u, 0.008) || joint(v, 0.008)) k *= 0.74;
      return {0.76 * k, 0.73 * k, 0.68 * k};
    }
    case sim::Surface::kCrosswalk: {
      double k = 0.85 + 0.3 * (grain(u, v, 32, 256, 20) - 0.5);
      if (u < 0.5) {  // painted bar, a little worn
        double paint = 0.95 + 0.05 * grain(u, v, 16, 128, 50);
        return {0.88 * paint, 0.88 * paint, 0.85 * paint};
      }
      return {0.27 * k, 0.28 * k, 0.29 * k};
    }
  }
  return {0.5, 0.5, 0.5};
}

}  // namespace

double surface_period(sim::Surface s) {
  switch (s) {
    case sim::Surface::kSidewalk: return 3.0;
    case sim::Surface::kRoad: return 4.0;
    case sim::Surface::kGrass: return 4.0;
    case sim::Surface::kIndoor: return 1.2;
    case sim::Surface::kCrosswalk: return 1.0;
  }
  return 1.0;
}

std::vector<std::uint8_t> ground_texture(sim::Surface s, int size) {
  std::vector<std::uint8_t> out(static_cast<size_t>(size) * size * 3);
  auto byte = [](double c) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(c * 255.0), 0L, 255L));
  };
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      Colour c = surface_texel(s, (x + 0.5) / size, (y + 0.5) / size);
      std::uint8_t* p = &out[(static_cast<size_t>(y) * size + x) * 3];
      p[0] = byte(c.r);
      p[1] = byte(c.g);
      p[2] = byte(c.b);
    }
  }
  return out;
}

}  // namespace socnav::render
