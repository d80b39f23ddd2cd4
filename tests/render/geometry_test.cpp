// CPU-side geometry of the renderer: unit meshes, polygon triangulation, static scene layers,
// figure levels of detail, ground textures, camera matrices.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "render/camera.h"
#include "render/ground_textures.h"
#include "render/meshes.h"
#include "render/person_figure.h"
#include "render/scene_geometry.h"
#include "render_test_util.h"

namespace socnav::render {
namespace {

TEST(RenderGeometry, UnitMeshesAreWoundOutwards) {
  for (MeshKind kind : {MeshKind::kBox, MeshKind::kLimb, MeshKind::kLimbBox, MeshKind::kSphere,
                        MeshKind::kSphereLow}) {
    Mesh m = make_mesh(kind);
    ASSERT_EQ(m.indices.size() % 3, 0u);
    Eigen::Vector3f centre(0, 0, 0);
    const size_t n = m.vertices.size() / 6;
    for (size_t i = 0; i < n; ++i) centre += Eigen::Vector3f(m.vertices[6 * i], m.vertices[6 * i + 1], m.vertices[6 * i + 2]);
    centre /= static_cast<float>(n);
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      auto v = [&](int k) {
        const float* p = &m.vertices[6 * m.indices[t + k]];
        return Eigen::Vector3f(p[0], p[1], p[2]);
      };
      Eigen::Vector3f normal = (v(1) - v(0)).cross(v(2) - v(0));
      Eigen::Vector3f mid = (v(0) + v(1) + v(2)) / 3.0f;
      EXPECT_GT(normal.dot(mid - centre), 0.0f) << "mesh " << static_cast<int>(kind) << " triangle " << t / 3;
    }
  }
  EXPECT_EQ(make_mesh(MeshKind::kSphere).indices.size(), 80u * 3);
  EXPECT_EQ(make_mesh(MeshKind::kSphereLow).indices.size(), 20u * 3);
}

double triangles_area(const std::vector<sim::Vec2>& poly, const std::vector<int>& tris) {
  double area = 0;
  for (size_t t = 0; t < tris.size(); t += 3) {
    sim::Vec2 a = poly[tris[t]], b = poly[tris[t + 1]], c = poly[tris[t + 2]];
    double cross = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    EXPECT_GT(cross, 0.0);  // counter-clockwise seen from above
    area += 0.5 * cross;
  }
  return area;
}

TEST(RenderGeometry, TriangulatesConcavePolygonsOfEitherWinding) {
  // An L shape: area 3.
  std::vector<sim::Vec2> ell = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  auto tris = triangulate(ell);
  EXPECT_EQ(tris.size(), 4u * 3);
  EXPECT_NEAR(triangles_area(ell, tris), 3.0, 1e-12);
  std::vector<sim::Vec2> clockwise(ell.rbegin(), ell.rend());
  EXPECT_NEAR(triangles_area(clockwise, triangulate(clockwise)), 3.0, 1e-12);
}

TEST(RenderGeometry, GroundLayersTopmostFirstAndSolidsWithIds) {
  sim::StaticMap map;
  map.regions.push_back({{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, sim::Surface::kRoad});
  map.regions.push_back({{{1, 1}, {2, 1}, {2, 2}, {1, 2}}, sim::Surface::kCrosswalk});
  map.walls.push_back({{{0, 5}, {4, 5}}, 2.0, 0.1});
  map.doors.push_back({{{1, 5}, {2, 5}}, 2.1});
  map.obstacles.push_back({{5, 5}, {6, 5}, {6, 6}});
  SceneGeometry g = build_scene_geometry(map);
  auto material = [](const StaticVertex& v) { return static_cast<int>(v.material); };
  const int ground = static_cast<int>(Material::kGround);
  ASSERT_EQ(g.ground.size(), 3u * 6);  // two quads (two triangles each) and the default quad
  EXPECT_EQ(material(g.ground.front()), ground + static_cast<int>(sim::Surface::kCrosswalk));
  EXPECT_EQ(material(g.ground[6]), ground + static_cast<int>(sim::Surface::kRoad));
  EXPECT_EQ(material(g.ground.back()), ground + static_cast<int>(sim::Surface::kSidewalk));
  bool wall = false, door = false, obstacle = false;
  for (const auto& v : g.solids) {
    wall = wall || v.id == kWallIdBase;
    door = door || v.id == kDoorIdBase;
    obstacle = obstacle || v.id == kObstacleIdBase;
    EXPECT_GE(v.position[2], 0.0f);
  }
  EXPECT_TRUE(wall && door && obstacle);
  EXPECT_NE(map_fingerprint(map), map_fingerprint(sim::StaticMap{}));
  sim::StaticMap moved = map;
  moved.walls[0].height = 2.5;
  EXPECT_NE(map_fingerprint(map), map_fingerprint(moved));
}

TEST(RenderGeometry, FigureFollowsHeightAndDetail) {
  sim::PersonState p;
  p.position = {1, 2};
  sim::PersonAttributes a = testing::plain_attributes();
  a.height = 1.9;
  auto top = [&](FigureDetail d) {
    std::vector<FigurePart> parts;
    append_figure(p, a, d, parts);
    float z = 0;
    for (const auto& part : parts) {
      Eigen::Vector3f c = part.model.translation();
      z = std::max(z, c.z());
    }
    return std::make_pair(z, parts.size());
  };
  auto [full_top, full_parts] = top(FigureDetail::kFull);
  auto [low_top, low_parts] = top(FigureDetail::kLow);
  EXPECT_NEAR(full_top, 0.935 * 1.9, 0.03);  // the hair's centre, just under the top
  EXPECT_NEAR(low_top, 0.925 * 1.9, 0.03);
  EXPECT_GT(full_parts, 2 * low_parts);
  EXPECT_EQ(detail_for_height(200), FigureDetail::kFull);
  EXPECT_EQ(detail_for_height(60), FigureDetail::kMedium);
  EXPECT_EQ(detail_for_height(10), FigureDetail::kLow);
  EXPECT_EQ(gait_amplitude(0.0), 0.0f);
  EXPECT_GT(gait_amplitude(1.3), 0.4f);
}

TEST(RenderGeometry, GroundTexturesAreDeterministicAndDistinct) {
  auto sidewalk = ground_texture(sim::Surface::kSidewalk, 64);
  EXPECT_EQ(sidewalk.size(), 64u * 64u * 3u);
  EXPECT_EQ(sidewalk, ground_texture(sim::Surface::kSidewalk, 64));
  auto mean = [](const std::vector<std::uint8_t>& t, int channel) {
    double s = 0;
    for (size_t i = channel; i < t.size(); i += 3) s += t[i];
    return s / (t.size() / 3);
  };
  auto road = ground_texture(sim::Surface::kRoad, 64), grass = ground_texture(sim::Surface::kGrass, 64);
  EXPECT_GT(mean(sidewalk, 0), mean(road, 0) + 60);
  EXPECT_GT(mean(grass, 1), mean(grass, 0) + 20);
}

TEST(RenderGeometry, CameraProjectionMatchesPinholeModel) {
  scenarios::CameraSpec spec;
  spec.pitch = -0.2;
  spec.mount_height = 1.2;
  Camera cam = make_camera({0, 0, 0}, spec);
  for (auto [x, y, z] : {std::array<double, 3>{3, 0, 1}, {5, 1, 0}, {8, -2, 2}}) {
    Eigen::Vector2f px;
    ASSERT_TRUE(cam.project(Eigen::Vector3f(x, y, z), px));
    auto want = testing::project(spec, x, y, z);
    EXPECT_NEAR(px.x(), want.x, 1e-3);
    EXPECT_NEAR(px.y(), want.y, 1e-3);
    // The GL matrices agree with project().
    Eigen::Vector4f clip = cam.projection() * cam.view() * Eigen::Vector4f(x, y, z, 1);
    EXPECT_NEAR(0.5f * (clip.x() / clip.w() + 1) * 384, px.x(), 1e-2);
    EXPECT_NEAR(0.5f * (1 - clip.y() / clip.w()) * 384, px.y(), 1e-2);
  }
  Eigen::Vector2f px;
  EXPECT_FALSE(cam.project(Eigen::Vector3f(-1, 0, 1), px));
}

}  // namespace
}  // namespace socnav::render
