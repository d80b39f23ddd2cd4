#pragma once
// The episode log with the per-step quantities that many metrics share computed once: the robot
// series (with the start pose prepended), finite-difference velocities, the closest person per
// step and the profile's collision list. Metrics read only this.
//
// Indexing: the log has T steps; robot sample 0 is the start pose at t = 0 and sample i (1..T)
// is the state at the end of log step i-1. Per-step arrays have T entries (log step order).
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "eval/metrics.h"

namespace socnav::eval {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct RobotSample {
  double t = 0;             // s
  sim::Vec2 p{0, 0};        // m
  double theta = 0;         // rad
  double v = 0, w = 0;      // m/s forward, rad/s yaw rate (as logged)
  sim::Vec2 velocity() const;  // m/s, world frame: v (cos theta, sin theta)
};

// A robot collision under the profile's definition.
struct Collision {
  double t = 0;            // s
  bool wall = false;
  int person = -1;
  bool robot_at_fault = false;
};

class MetricContext {
  // The log cut at the termination step when params.end_at_termination (else empty); declared
  // first so that `log` can refer to it.
  sim::EpisodeLog cut_;

 public:
  MetricContext(const sim::EpisodeLog& log, const EpisodeInfo& info, const MetricParams& params);
  MetricContext(const MetricContext&) = delete;  // `log` may refer to cut_
  MetricContext& operator=(const MetricContext&) = delete;

  const sim::EpisodeLog& log;  // the episode's log, or cut_ (params.end_at_termination)
  const EpisodeInfo& info;
  const MetricParams& params;
  double dt;

  size_t steps() const { return log.steps.size(); }          // T
  std::vector<RobotSample> robot;                            // (T+1)
  std::vector<sim::Vec2> displacement_velocity;              // (T) (p_i - p_{i-1}) / dt, m/s
  std::vector<int> closest;                                  // (T) min-d_s person, -1 none
  std::vector<double> closest_ds;                            // (T) m, NaN when none active
  std::vector<double> closest_dc;                            // (T) m, centre distance, NaN
  bool any_person = false;                                   // someone active at some step
  bool any_group = false;                                    // some active person in a group
  std::vector<Collision> collisions;                         // time order
  std::vector<sim::Segment> colliders;                       // the map's collider edges

  double person_radius(size_t k) const;
  // The map queries of sim/core/map.h on the cached collider list (no map: clear, +inf).
  bool line_of_sight(const sim::Vec2& a, const sim::Vec2& b) const;
  double distance_to_walls(const sim::Vec2& p) const;
  // Centre and surface distance from robot sample `i + 1` to person k at log step i.
  double centre_distance(size_t step, size_t k) const;
  double surface_distance(size_t step, size_t k) const;
  // Calls f(k, person) for every active person of log step i.
  template <class F>
  void for_people(size_t step, F&& f) const {
    const auto& people = log.steps[step].people;
    for (size_t k = 0; k < people.size(); ++k)
      if (people[k].active) f(k, people[k]);
  }
  // A per-episode quantity several metrics share (force sums, cost series, ...), computed on
  // first use under `key` and kept for the context's lifetime.
  template <class T, class F>
  const T& memo(const std::string& key, F&& compute) const {
    auto it = memo_.find(key);
    if (it == memo_.end()) it = memo_.emplace(key, std::make_shared<T>(compute())).first;
    return *static_cast<const T*>(it->second.get());
  }

  double goal_radius() const;   // m, the profile's (resolved)
  double reach_time() const { return reach_time_; }  // s, first arrival; NaN if never
  bool success() const { return success_; }
  double duration() const { return robot.back().t; }
  double path_length() const { return path_length_; }
  // l* and its waypoints (computed on first use from the map when not given).
  double reference_length() const;
  const std::vector<sim::Vec2>& reference_path() const;

 private:
  void find_collisions();
  void find_success();
  void compute_reference() const;

  double path_length_ = 0;
  double reach_time_ = kNaN;
  bool success_ = false;
  mutable bool reference_done_ = false;
  mutable double reference_length_ = kNaN;
  mutable std::vector<sim::Vec2> reference_path_;
  mutable std::map<std::string, std::shared_ptr<void>> memo_;
};

// Small helpers for NaN-aware statistics of a series: empty -> NaN.
double mean_of(const std::vector<double>& xs);
double min_of(const std::vector<double>& xs);
double max_of(const std::vector<double>& xs);

// Fault rule for a robot-person encounter (same as the simulator's): the robot is at fault when
// its speed toward the person is at least the person's speed toward the robot.
bool robot_at_fault(const sim::Vec2& robot_p, const sim::Vec2& robot_v, const sim::Vec2& person_p,
                    const sim::Vec2& person_v);

}  // namespace socnav::eval
