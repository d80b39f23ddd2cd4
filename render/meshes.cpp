#include "render/meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace socnav::render {
namespace {

constexpr int kLimbSides = 8;
constexpr int kDiscSides = 12;

struct Builder {
  Mesh mesh;
  std::uint32_t vertex(float x, float y, float z, float nx, float ny, float nz) {
    mesh.vertices.insert(mesh.vertices.end(), {x, y, z, nx, ny, nz});
    return static_cast<std::uint32_t>(mesh.vertices.size() / 6 - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  }
};

Mesh box() {
  Builder b;
  // One face per axis direction; corners listed counter-clockwise seen from outside.
  const std::array<std::array<float, 3>, 6> normals = {
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  for (const auto& n : normals) {
    // Two tangents u, v with u x v = n.
    std::array<float, 3> u, v;
    if (n[0] != 0) {
      u = {0, n[0], 0};
      v = {0, 0, 1};
    } else if (n[1] != 0) {
      u = {-n[1], 0, 0};
      v = {0, 0, 1};
    } else {
      u = {1, 0, 0};
      v = {0, n[2], 0};
    }
    std::uint32_t first = 0;
    const std::array<std::array<float, 2>, 4> corners = {{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
    for (int i = 0; i < 4; ++i) {
      float su = corners[i][0] * 0.5f, sv = corners[i][1] * 0.5f;
      std::uint32_t id = b.vertex(0.5f * n[0] + su * u[0] + sv * v[0],
                                  0.5f * n[1] + su * u[1] + sv * v[1],
                                  0.5f * n[2] + su * u[2] + sv * v[2], n[0], n[1], n[2]);
      if (i == 0) first = id;
    }
    b.triangle(first, first + 1, first + 2);
    b.triangle(first, first + 2, first + 3);
  }
  return std::move(b.mesh);
}

Mesh limb() {
  Builder b;
  const float step = 2.0f * static_cast<float>(M_PI) / kLimbSides;
  // Sides: a ring at z = 0 and one at z = -1 with outward normals.
  for (int i = 0; i < kLimbSides; ++i) {
    float c = std::cos(i * step), s = std::sin(i * step);
    b.vertex(c, s, 0, c, s, 0);
    b.vertex(c, s, -1, c, s, 0);
  }
  for (int i = 0; i < kLimbSides; ++i) {
    std::uint32_t top0 = 2 * i, bot0 = 2 * i + 1;
    std::uint32_t top1 = 2 * ((i + 1) % kLimbSides), bot1 = top1 + 1;
    b.triangle(bot0, bot1, top1);
    b.triangle(bot0, top1, top0);
  }
  // Caps, flat.
  for (int cap = 0; cap < 2; ++cap) {
    float z = cap == 0 ? 0.0f : -1.0f, nz = cap == 0 ? 1.0f : -1.0f;
    std::uint32_t first = 0;
    for (int i = 0; i < kLimbSides; ++i) {
      std::uint32_t id = b.vertex(std::cos(i * step), std::sin(i * step), z, 0, 0, nz);
      if (i == 0) first = id;
    }
    for (int i = 1; i + 1 < kLimbSides; ++i) {  // fan from the first ring vertex
      if (cap == 0) b.triangle(first, first + i, first + i + 1);
      else b.triangle(first, first + i + 1, first + i);
    }
  }
  return std::move(b.mesh);
}

Mesh sphere(bool subdivide) {
  // Icosahedron, each face split in four, vertices pushed onto the unit sphere.
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<std::array<float, 3>> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                              {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                              {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> faces = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
  auto midpoint = [&](std::uint32_t a, std::uint32_t c) {
    auto key = std::make_pair(std::min(a, c), std::max(a, c));
    auto it = midpoints.find(key);
    if (it != midpoints.end()) return it->second;
    std::array<float, 3> m;
    for (int k = 0; k < 3; ++k) m[k] = 0.5f * (points[a][k] + points[c][k]);
    points.push_back(m);
    auto id = static_cast<std::uint32_t>(points.size() - 1);
    midpoints[key] = id;
    return id;
  };
  Builder b;
  std::vector<std::array<std::uint32_t, 3>> fine;
  for (const auto& f : faces) {
    if (!subdivide) {
      fine.push_back(f);
      continue;
    }
    std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
    fine.push_back({f[0], ab, ca});
    fine.push_back({f[1], bc, ab});
    fine.push_back({f[2], ca, bc});
    fine.push_back({ab, bc, ca});
  }
  for (const auto& p : points) {
    float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    b.vertex(p[0] / len, p[1] / len, p[2] / len, p[0] / len, p[1] / len, p[2] / len);
  }
  for (const auto& f : fine) b.triangle(f[0], f[1], f[2]);
  return std::move(b.mesh);
}

Mesh disc() {
  Builder b;
  const float step = 2.0f * static_cast<float>(M_PI) / kDiscSides;
  std::uint32_t centre = b.vertex(0, 0, 0, 0, 0, 1);
  for (int i = 0; i < kDiscSides; ++i) b.vertex(std::cos(i * step), std::sin(i * step), 0, 0, 0, 1);
  for (int i = 0; i < kDiscSides; ++i)
    b.triangle(centre, centre + 1 + i, centre + 1 + (i + 1) % kDiscSides);
  return std::move(b.mesh);
}

}  // namespace

Mesh make_mesh(MeshKind kind) {
  switch (kind) {
    case MeshKind::kBox: return box();
    case MeshKind::kLimb: return limb();
    case MeshKind::kLimbBox: {
      Mesh m = box();
      for (size_t i = 0; i < m.vertices.size(); i += 6) {
        m.vertices[i] *= 2.0f;
        m.vertices[i + 1] *= 2.0f;
        m.vertices[i + 2] -= 0.5f;
      }
      return m;
    }
    case MeshKind::kSphere: return sphere(true);
    case MeshKind::kSphereLow: return sphere(false);
    case MeshKind::kDisc: return disc();
  }
  return {};
}

}  // namespace socnav::render
