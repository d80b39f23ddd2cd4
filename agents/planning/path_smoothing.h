#pragma once
// Deterministic post-processing of a planner's polyline for a unicycle: greedy shortcuts, then
// every corner rounded by the largest circular arc (up to a turning radius) that stays valid.
// OMPL's own PathSimplifier draws from an unseeded RNG, so socnav does this itself.
#include <functional>
#include <vector>

#include "sim/core/types.h"

namespace socnav::agents {

using SegmentCheck = std::function<bool(const sim::Vec2&, const sim::Vec2&)>;
using SegmentCost = std::function<double(const sim::Vec2&, const sim::Vec2&)>;
using PointCheck = std::function<bool(const sim::Vec2&)>;

// Keeps the first and last points; from each kept point jumps to the farthest later point whose
// straight segment passes `ok` and costs no more than the stretch of path it replaces.
std::vector<sim::Vec2> shortcut_path(const std::vector<sim::Vec2>& points, const SegmentCheck& ok,
                                     const SegmentCost& cost);

// Dense poses (about `step` m apart, heading = tangent) along `points` with corners rounded by
// arcs of radius <= `radius` (halved up to twice when an arc point fails `ok`; a corner that
// cannot be rounded becomes a turn on the spot). The first pose is at points[0] with
// `start_heading`; when the first segment leaves at more than `max_start_turn` rad from it, the
// robot first turns on the spot.
std::vector<sim::Pose2> fillet_path(const std::vector<sim::Vec2>& points, double radius,
                                    double step, const PointCheck& ok, double start_heading,
                                    double max_start_turn = 0.5);

}  // namespace socnav::agents
