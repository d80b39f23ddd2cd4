// sim::shortest_path: lengths against closed-form answers, unreachable goals, clearance.
#include "sim/core/shortest_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace socnav::sim {
namespace {

StaticMap with_walls(const std::vector<Segment>& segments) {
  StaticMap m;
  for (const auto& s : segments) m.walls.push_back({s, 2.5, 0.1});
  return m;
}

double length(const std::vector<Vec2>& p) {
  double l = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) l += (p[i + 1] - p[i]).norm();
  return l;
}

// Grouped into few tests (few processes under ctest); each case is a SCOPED_TRACE.
TEST(ShortestPath, MatchesClosedFormLengths) {
  {
    SCOPED_TRACE("EmptyMapIsStraightLine");
    StaticMap m;
    EXPECT_DOUBLE_EQ(shortest_path_length(m, {0, 0}, {3, 4}, 0.3), 5.0);
    auto p = shortest_path(m, {0, 0}, {3, 4}, 0.3);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(shortest_path_length(m, {1, 1}, {1, 1}, 0.3), 0.0);
  }
  {
    // A thin wall x = 0, y in [-1, 5]; going from (-2, 0) to (2, 0) with clearance c wraps the
    // disc of radius c around the wall's end (0, -1): two tangents and an arc.
    SCOPED_TRACE("WrapsWallEndLikeTheTrueShortestPath");
    StaticMap m = with_walls({{{0, -1}, {0, 5}}});
    const double c = 0.3;
    const Vec2 a(-2, 0), b(2, 0), o(0, -1);
    const double d = (a - o).norm();
    const double tangent = std::sqrt(d * d - c * c);
    // The path goes round below o: the angle from oa to ob through -y, less both tangent angles.
    const double angle_below = 2 * M_PI - 2 * std::atan2(2.0, 1.0);
    const double arc = angle_below - 2 * std::acos(c / d);
    const double truth = 2 * tangent + c * arc;
    double l = shortest_path_length(m, a, b, c);
    EXPECT_GE(l, truth - 1e-6) << "a feasible path is never shorter than the true one";
    EXPECT_LT(l - truth, 0.01) << "l = " << l << ", true = " << truth;
  }
  {
    SCOPED_TRACE("PointAroundSquareObstacleVisitsCorners");
    StaticMap m;
    m.obstacles.push_back({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
    double l = shortest_path_length(m, {-3, 0}, {3, 0}, 0.0);
    EXPECT_GE(l, 2 * std::sqrt(5.0) + 2 - 1e-9);
    EXPECT_NEAR(l, 2 * std::sqrt(5.0) + 2, 0.02);
  }
  {
    SCOPED_TRACE("NarrowGapDependsOnClearance");
    // Wall across y = 0 with a 0.5 m gap at x in [2, 2.5].
    StaticMap m = with_walls({{{-10, 0}, {2, 0}}, {{2.5, 0}, {10, 0}}});
    // Too narrow for c = 0.3: the path must go round the far end of the wall at x = 10.
    EXPECT_GT(shortest_path_length(m, {2.25, -2}, {2.25, 2}, 0.3), 2 * std::hypot(7.75, 2.0));
    EXPECT_NEAR(shortest_path_length(m, {2.25, -2}, {2.25, 2}, 0.2), 4.0, 1e-9);
    // From (0, -2) to (0, 2) round the disc of radius 0.2 at the gap's edge (2, 0): two tangents of
    // length sqrt(8 - c^2) and the arc between them (3 pi / 2 - 2 acos(c / d), about 98 degrees).
    const double c = 0.2, d = std::sqrt(8.0);
    const double truth = 2 * std::sqrt(d * d - c * c) + c * (1.5 * M_PI - 2 * std::acos(c / d));
    double l = shortest_path_length(m, {0, -2}, {0, 2}, c);
    EXPECT_GE(l, truth - 1e-9);
    EXPECT_LT(l - truth, 0.02) << "l = " << l << ", true = " << truth;
  }
}

TEST(ShortestPath, ReachabilityAndClearance) {
  {
    SCOPED_TRACE("WaypointsKeepTheClearance");
    // A corridor with a doorway offset to one side: the path must bend twice.
    StaticMap m = with_walls(
        {{{0, -2}, {10, -2}}, {{0, 2}, {10, 2}}, {{5, -2}, {5, 0.5}}, {{5, 1.5}, {5, 2}}});
    const double c = 0.3;
    auto p = shortest_path(m, {1, -1}, {9, -1}, c);
    ASSERT_GE(p.size(), 3u);
    EXPECT_EQ(p.front(), Vec2(1, -1));
    EXPECT_EQ(p.back(), Vec2(9, -1));
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      EXPECT_TRUE(segment_clear(m, p[i], p[i + 1], c - 1e-6)) << "segment " << i;
    }
    // Through the gap y in (0.5, 1.5), whose usable width for c = 0.3 is y in [0.8, 1.2].
    // Lower bound: straight up to y = 0.8 at the gap and back down, 2 * |(4, 1.8)|.
    double l = length(p);
    EXPECT_GE(l, 2 * std::hypot(4.0, 1.8) - 1e-9);
    EXPECT_LT(l, 2 * std::hypot(4.0, 1.8) + 0.03);
    EXPECT_DOUBLE_EQ(l, shortest_path_length(m, {1, -1}, {9, -1}, c));
  }
  {
    SCOPED_TRACE("ClosedRoomIsUnreachable");
    StaticMap m =
        with_walls({{{0, 0}, {4, 0}}, {{4, 0}, {4, 4}}, {{4, 4}, {0, 4}}, {{0, 4}, {0, 0}}});
    EXPECT_TRUE(std::isinf(shortest_path_length(m, {2, 2}, {6, 2}, 0.3)));
    EXPECT_TRUE(shortest_path(m, {2, 2}, {6, 2}, 0.3).empty());
    // Even a point cannot pass a zero-thickness wall between two grid cells.
    EXPECT_TRUE(std::isinf(shortest_path_length(m, {2, 2}, {6, 2}, 0.0)));
    EXPECT_NEAR(shortest_path_length(m, {1, 1}, {3, 3}, 0.3), std::sqrt(8.0), 1e-12);
  }
  {
    SCOPED_TRACE("EndpointWithoutClearanceHasNoPath");
    StaticMap m;
    m.obstacles.push_back({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
    EXPECT_TRUE(std::isinf(shortest_path_length(m, {0, 0}, {3, 0}, 0.1)));    // inside
    EXPECT_TRUE(std::isinf(shortest_path_length(m, {1.2, 0}, {3, 0}, 0.3)));  // too close
    EXPECT_FALSE(std::isinf(shortest_path_length(m, {1.4, 0}, {3, 0}, 0.3)));
  }
  {
    SCOPED_TRACE("GridReachabilityAgreesWithPaths");
    StaticMap m =
        with_walls({{{0, 0}, {4, 0}}, {{4, 0}, {4, 4}}, {{4, 4}, {0, 4}}, {{0, 4}, {0, 1}}});
    ClearanceGrid grid(m, 0.3, {{6, 2}, {-3, 2}});
    EXPECT_TRUE(grid.reachable({2, 2}, {-3, 2}));  // out through the 1 m opening at x = 0
    EXPECT_TRUE(grid.reachable({2, 2}, {6, 2}));
    EXPECT_FALSE(grid.reachable({2, 2}, {2, 0.1}));  // no clearance there
    auto p = grid.path({2, 2}, {6, 2});
    ASSERT_FALSE(p.empty());
    EXPECT_GT(length(p), 6.0);
  }
}

TEST(ShortestPath, Deterministic) {
  {
    SCOPED_TRACE("Deterministic");
    StaticMap m = with_walls({{{0, -2}, {10, -2}}, {{0, 2}, {10, 2}}, {{5, -2}, {5, 0.5}}});
    m.obstacles.push_back({{2, -1}, {3, -1}, {3, 0}, {2, 0}});
    auto p1 = shortest_path(m, {1, -1.5}, {9, -1.5}, 0.25);
    auto p2 = shortest_path(m, {1, -1.5}, {9, -1.5}, 0.25);
    ASSERT_EQ(p1.size(), p2.size());
    for (size_t i = 0; i < p1.size(); ++i) EXPECT_EQ(p1[i], p2[i]);
  }
}

}  // namespace
}  // namespace socnav::sim
