#include "render/scene_geometry.h"

#include "render/ground_textures.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace socnav::render {
namespace {

using sim::Vec2;
using Vec3 = Eigen::Vector3d;

constexpr sim::Rgb kWallIndoor{224, 218, 204};
constexpr sim::Rgb kWallOutdoor{172, 160, 146};
constexpr sim::Rgb kDoorFrame{104, 70, 44};
constexpr sim::Rgb kObstacle{128, 122, 114};
constexpr sim::Rgb kCeiling{236, 236, 232};
constexpr double kDoorPostWidth = 0.09;  // m
constexpr double kDoorDepth = 0.18;      // m, a little deeper than a wall

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += cross2(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

class Writer {
 public:
  Writer(std::vector<StaticVertex>& out, sim::Rgb colour, Material material, std::uint32_t id)
      : out_(out), material_(material), id_(id) {
    colour_[0] = colour.r / 255.0f;
    colour_[1] = colour.g / 255.0f;
    colour_[2] = colour.b / 255.0f;
  }
  void vertex(const Vec3& p, const Vec3& n, double u, double v) {
    StaticVertex s{};
    for (int k = 0; k < 3; ++k) {
      s.position[k] = static_cast<float>(p[k]);
      s.normal[k] = static_cast<float>(n[k]);
      s.colour[k] = colour_[k];
    }
    s.uv[0] = static_cast<float>(u);
    s.uv[1] = static_cast<float>(v);
    s.material = static_cast<float>(static_cast<int>(material_));
    s.id = id_;
    out_.push_back(s);
  }
  // Quad p0..p3 with uv per corner; wound so that its front faces along n.
  void quad(const std::array<Vec3, 4>& p, const Vec3& n, const std::array<Vec2, 4>& uv) {
    std::array<int, 6> order = {0, 1, 2, 0, 2, 3};
    if ((p[1] - p[0]).cross(p[2] - p[0]).dot(n) < 0) order = {0, 2, 1, 0, 3, 2};
    for (int i : order) vertex(p[i], n, uv[i].x(), uv[i].y());
  }
  // Axis-aligned-in-plan box: a footprint rectangle (4 corners, either winding) from z0 to z1,
  // sides and top. `along` maps a plan point to the u coordinate of the side faces.
  void prism(const std::vector<Vec2>& footprint, double z0, double z1, bool top) {
    const double area = signed_area(footprint);
    for (size_t i = 0; i < footprint.size(); ++i) {
      const Vec2& a = footprint[i];
      const Vec2& b = footprint[(i + 1) % footprint.size()];
      Vec2 d = b - a;
      double len = d.norm();
      if (len < 1e-9) continue;
      // Outward normal: right of the edge for counter-clockwise footprints.
      Vec2 out = area > 0 ? Vec2(d.y(), -d.x()) / len : Vec2(-d.y(), d.x()) / len;
      Vec3 n(out.x(), out.y(), 0);
      quad({Vec3(a.x(), a.y(), z0), Vec3(b.x(), b.y(), z0), Vec3(b.x(), b.y(), z1),
            Vec3(a.x(), a.y(), z1)},
           n, {Vec2(0, z0), Vec2(len, z0), Vec2(len, z1), Vec2(0, z1)});
    }
    if (top) polygon(footprint, z1, Vec3(0, 0, 1));
  }
  // A flat polygon at height z facing n (+z or -z).
  void polygon(const std::vector<Vec2>& poly, double z, const Vec3& n, const Vec2& u_axis = {1, 0},
               double uv_scale = 1.0) {
    Vec2 v_axis(-u_axis.y(), u_axis.x());
    std::vector<int> tris = triangulate(poly);
    for (size_t t = 0; t + 2 < tris.size(); t += 3) {
      std::array<int, 3> idx = {tris[t], tris[t + 1], tris[t + 2]};
      if (n.z() < 0) std::swap(idx[1], idx[2]);
      for (int i : idx) {
        const Vec2& p = poly[i];
        vertex(Vec3(p.x(), p.y(), z), n, p.dot(u_axis) * uv_scale, p.dot(v_axis) * uv_scale);
      }
    }
  }

 private:
  std::vector<StaticVertex>& out_;
  float colour_[3];
  Material material_;
  std::uint32_t id_;
};

std::vector<Vec2> rectangle_along(const Vec2& a, const Vec2& b, double thickness) {
  Vec2 d = b - a;
  double len = d.norm();
  Vec2 n = len > 1e-12 ? Vec2(-d.y(), d.x()) / len : Vec2(0, 1);
  Vec2 h = 0.5 * thickness * n;
  return {a - h, b - h, b + h, a + h};
}

// The direction the stripes of a crosswalk alternate along: its longest edge.
Vec2 longest_edge_direction(const std::vector<Vec2>& poly) {
  Vec2 best(1, 0);
  double best_len = -1;
  for (size_t i = 0; i < poly.size(); ++i) {
    Vec2 d = poly[(i + 1) % poly.size()] - poly[i];
    if (d.norm() > best_len + 1e-9) {
      best_len = d.norm();
      best = d / std::max(d.norm(), 1e-12);
    }
  }
  return best;
}

double ceiling_height(const sim::StaticMap& map) {
  double h = 0;
  for (const auto& w : map.walls) h = std::max(h, w.height);
  return h > 0 ? h : 3.0;
}

}  // namespace

std::vector<int> triangulate(const std::vector<Vec2>& polygon) {
  const int n = static_cast<int>(polygon.size());
  std::vector<int> out;
  if (n < 3) return out;
  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) ring[i] = i;
  if (signed_area(polygon) < 0) std::reverse(ring.begin(), ring.end());
  auto inside = [&](const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    return cross2(b - a, p - a) >= 0 && cross2(c - b, p - b) >= 0 && cross2(a - c, p - c) >= 0;
  };
  int guard = 0;
  while (ring.size() > 3 && guard++ < n * n) {
    bool clipped = false;
    const int m = static_cast<int>(ring.size());
    for (int i = 0; i < m; ++i) {
      int ia = ring[(i + m - 1) % m], ib = ring[i], ic = ring[(i + 1) % m];
      const Vec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
      if (cross2(b - a, c - b) <= 1e-12) continue;  // reflex or degenerate corner
      bool ear = true;
      for (int j : ring) {
        if (j == ia || j == ib || j == ic) continue;
        if (inside(polygon[j], a, b, c)) {
          ear = false;
          break;
        }
      }
      if (!ear) continue;
      out.insert(out.end(), {ia, ib, ic});
      ring.erase(ring.begin() + i);
      clipped = true;
      break;
    }
    if (!clipped) break;  // self-intersecting input: keep what was clipped, fan the rest
  }
  for (size_t i = 1; i + 1 < ring.size(); ++i) out.insert(out.end(), {ring[0], ring[i], ring[i + 1]});
  return out;
}

SceneGeometry build_scene_geometry(const sim::StaticMap& map) {
  SceneGeometry g;
  auto b = map.bounds();
  if (!std::isfinite(b[0])) b = {0, 0, 0, 0};
  const double m = kGroundMargin;
  auto ground_material = [](sim::Surface s) {
    return static_cast<Material>(static_cast<int>(Material::kGround) + static_cast<int>(s));
  };
  // Topmost layer first: the renderer lets each ground pixel be written once (stencil), so the
  // last region in the map wins and the default surface only fills what no region covers.
  for (auto it = map.regions.rbegin(); it != map.regions.rend(); ++it) {
    Writer w(g.ground, {}, ground_material(it->surface), kBackgroundId);
    const Vec2 axis = it->surface == sim::Surface::kCrosswalk ? longest_edge_direction(it->polygon)
                                                              : Vec2(1, 0);
    w.polygon(it->polygon, 0.0, Vec3(0, 0, 1), axis, 1.0 / surface_period(it->surface));
  }
  {
    Writer w(g.ground, {}, ground_material(map.default_surface), kBackgroundId);
    w.polygon({{b[0] - m, b[1] - m}, {b[2] + m, b[1] - m}, {b[2] + m, b[3] + m}, {b[0] - m, b[3] + m}},
              0.0, Vec3(0, 0, 1), Vec2(1, 0), 1.0 / surface_period(map.default_surface));
  }

  const sim::Rgb wall_colour = map.indoor ? kWallIndoor : kWallOutdoor;
  for (size_t i = 0; i < map.walls.size(); ++i) {
    const auto& wall = map.walls[i];
    Writer w(g.solids, wall_colour, Material::kWall, kWallIdBase + static_cast<std::uint32_t>(i));
    w.prism(rectangle_along(wall.segment.a, wall.segment.b, wall.thickness), 0.0, wall.height, true);
  }
  for (size_t i = 0; i < map.doors.size(); ++i) {
    const auto& door = map.doors[i];
    Writer w(g.solids, kDoorFrame, Material::kPlain, kDoorIdBase + static_cast<std::uint32_t>(i));
    Vec2 a = door.segment.a, c = door.segment.b;
    Vec2 d = c - a;
    double len = d.norm();
    if (len < 1e-6) continue;
    Vec2 u = d / len, post = kDoorPostWidth * u;
    w.prism(rectangle_along(a, a + post, kDoorDepth), 0.0, door.height, true);
    w.prism(rectangle_along(c - post, c, kDoorDepth), 0.0, door.height, true);
    w.prism(rectangle_along(a, c, kDoorDepth), door.height - kDoorPostWidth, door.height, true);
  }
  for (size_t i = 0; i < map.obstacles.size(); ++i) {
    Writer w(g.solids, kObstacle, Material::kPlain, kObstacleIdBase + static_cast<std::uint32_t>(i));
    w.prism(map.obstacles[i], 0.0, kObstacleHeight, true);
  }
  if (map.indoor) {
    Writer w(g.solids, kCeiling, Material::kCeiling, kBackgroundId);
    const double e = 1.0;
    w.polygon({{b[0] - e, b[1] - e}, {b[2] + e, b[1] - e}, {b[2] + e, b[3] + e}, {b[0] - e, b[3] + e}},
              ceiling_height(map), Vec3(0, 0, -1));
  }
  return g;
}

std::uint64_t map_fingerprint(const sim::StaticMap& map) {
  std::uint64_t h = 1469598103934665603ULL;
  auto bytes = [&](const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  };
  auto num = [&](double v) { bytes(&v, sizeof v); };
  auto point = [&](const Vec2& p) { num(p.x()); num(p.y()); };
  for (const auto& w : map.walls) { point(w.segment.a); point(w.segment.b); num(w.height); num(w.thickness); }
  num(-1);
  for (const auto& d : map.doors) { point(d.segment.a); point(d.segment.b); num(d.height); }
  num(-2);
  for (const auto& o : map.obstacles) { for (const auto& p : o) point(p); num(-3); }
  num(-4);
  for (const auto& r : map.regions) { for (const auto& p : r.polygon) point(p); num(static_cast<int>(r.surface)); }
  num(static_cast<int>(map.default_surface));
  num(map.indoor ? 1 : 0);
  return h;
}

}  // namespace socnav::render
