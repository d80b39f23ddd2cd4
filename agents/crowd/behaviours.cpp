// Behaviours: stand, waypoints (once or cyclic), wander in a region, queue, trajectory replay.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "agents/crowd/behaviour.h"
#include "common/outside_file.h"

namespace socnav::agents {
namespace {

using sim::Vec2;

// Toward `target` at `speed`, slowing so as not to overshoot it.
Vec2 arrive(const Vec2& from, const Vec2& target, double speed) {
  Vec2 to = target - from;
  double d = to.norm();
  return d > 1e-9 ? Vec2(to / d * std::min(speed, d)) : Vec2(0, 0);
}

class StandBehaviour : public Behaviour {
 public:
  explicit StandBehaviour(std::optional<double> heading) : heading_(heading) {}
  Intent intent(const sim::PersonState&, const sim::PersonAttributes&,
                const BehaviourContext&) override {
    Intent i;
    i.heading = heading_;
    return i;
  }

 private:
  std::optional<double> heading_;
};

// Walks through the waypoints at the person's preferred speed, slowing into the last one; with
// `loop: true` it starts over, so the route never ends.
class WaypointBehaviour : public Behaviour {
 public:
  WaypointBehaviour(std::vector<Vec2> waypoints, bool loop, double tolerance)
      : waypoints_(std::move(waypoints)), loop_(loop), tolerance_(tolerance) {}

  Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attr,
                const BehaviourContext&) override {
    while (next_ < waypoints_.size() && (waypoints_[next_] - self.position).norm() < tolerance_) {
      ++next_;
      if (next_ == waypoints_.size() && loop_) next_ = 0;
    }
    Intent i;
    if (next_ >= waypoints_.size()) return i;
    Vec2 to = waypoints_[next_] - self.position;
    double d = to.norm();
    bool last = !loop_ && next_ + 1 == waypoints_.size();
    double speed = attr.preferred_speed;
    if (last) speed = std::min(speed, d);  // arrive, don't overshoot
    i.velocity = d > 1e-9 ? Vec2(to / d * speed) : Vec2(0, 0);
    return i;
  }

 private:
  std::vector<Vec2> waypoints_;
  bool loop_;
  double tolerance_;
  size_t next_ = 0;
};

// Picks a random free point of the region, walks there, pauses a random time, repeats.
class WanderBehaviour : public Behaviour {
 public:
  WanderBehaviour(std::vector<Vec2> region, double pause_min, double pause_max, double radius)
      : region_(std::move(region)), pause_min_(pause_min), pause_max_(pause_max), radius_(radius) {}

  Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attr,
                const BehaviourContext& ctx) override {
    const double t = ctx.snapshot.t;
    if (!target_ || (t >= pause_until_ && paused_)) {
      target_ = sample_free_point(region_, radius_, ctx.map, {}, ctx.rng);
      paused_ = false;
      if (!target_) target_ = self.position;
    }
    Intent i;
    if (!paused_ && (*target_ - self.position).norm() < 0.3) {
      paused_ = true;
      pause_until_ = t + ctx.rng.uniform(pause_min_, pause_max_);
    }
    if (!paused_) i.velocity = arrive(self.position, *target_, attr.preferred_speed);
    return i;
  }

 private:
  std::vector<Vec2> region_;
  double pause_min_, pause_max_, radius_;
  std::optional<Vec2> target_;
  bool paused_ = false;
  double pause_until_ = 0;
};

// One queue, shared by everyone whose queue behaviour names the same head point: people line up
// behind the head at `spacing`, the first is served for `service_time` and then walks to the
// exit; the others step forward.
struct QueueState {
  Vec2 head{0, 0}, direction{1, 0};  // the line extends from head along direction (unit)
  double spacing = 0.8, service_time = 5.0;
  std::vector<size_t> waiting;  // person indices, front first
  std::vector<size_t> served;
  double service_started = -1;  // s; -1 while the front is not yet at the head
  double last_update = -1;

  void update(const sim::Snapshot& snap) {
    if (snap.t == last_update) return;
    last_update = snap.t;
    if (waiting.empty()) return;
    const sim::PersonState& front = snap.people[waiting.front()];
    if (service_started < 0) {
      if ((front.position - head).norm() < 0.3) service_started = snap.t;
    } else if (snap.t - service_started >= service_time) {
      served.push_back(waiting.front());
      waiting.erase(waiting.begin());
      service_started = -1;
    }
  }
};

class QueueBehaviour : public Behaviour {
 public:
  QueueBehaviour(std::shared_ptr<QueueState> queue, Vec2 exit)
      : queue_(std::move(queue)), exit_(exit) {}

  Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attr,
                const BehaviourContext& ctx) override {
    QueueState& q = *queue_;
    if (!joined_) {  // join at the back, in the order people first ask
      joined_ = true;
      q.waiting.push_back(ctx.self);
    }
    q.update(ctx.snapshot);
    Intent i;
    auto it = std::find(q.waiting.begin(), q.waiting.end(), ctx.self);
    if (it == q.waiting.end()) {  // served: leave
      i.velocity = arrive(self.position, exit_, attr.preferred_speed);
      return i;
    }
    const double rank = static_cast<double>(it - q.waiting.begin());
    const Vec2 slot = q.head + rank * q.spacing * q.direction;
    i.velocity = arrive(self.position, slot, attr.preferred_speed);
    if ((slot - self.position).norm() < 0.3)
      i.heading = std::atan2(-q.direction.y(), -q.direction.x());
    return i;
  }

 private:
  std::shared_ptr<QueueState> queue_;
  Vec2 exit_;
  bool joined_ = false;
};

struct ReplaySpec {
  std::shared_ptr<const Tracks> tracks;
  const std::vector<TrackSample>* track = nullptr;
  double frame_period = 1.0;   // s per file time unit
  double start_time = 0;       // file time shown at t = 0
  double switch_distance = 0;  // m; 0: never hand over for distance
  double switch_ttc = 0;       // s; 0: never hand over for time to collision
};

// Plays a recorded track (position set every step). It hands the person over to the crowd model
// for good once the robot comes within switch_distance, or the constant-velocity time to collision
// (recorded velocity against the robot's) drops below switch_ttc; the person then heads for the
// track's end and leaves there once the recording is over.
class ReplayBehaviour : public Behaviour {
 public:
  explicit ReplayBehaviour(ReplaySpec spec) : spec_(std::move(spec)) {}

  Intent intent(const sim::PersonState& self, const sim::PersonAttributes& attr,
                const BehaviourContext& ctx) override {
    Intent i;
    if (left_) {
      i.active = false;
      return i;
    }
    // The state at the end of this step: the physics moves the person there.
    const double file_t = spec_.start_time + (ctx.snapshot.t + ctx.dt) / spec_.frame_period;
    Vec2 p, v;
    const bool on_track = track_state(*spec_.track, file_t, spec_.frame_period, p, v);
    if (on_track) i.recorded = sim::RecordedPosition{-1, p, true};
    if (!switched_ && !on_track) {
      i.active = false;
      return i;
    }
    if (!switched_ && self.active && should_switch(self, attr, ctx.snapshot.robot, v))
      switched_ = true;
    if (switched_) {
      const Vec2 exit = spec_.track->back().position;
      constexpr double kExitRadius = 0.5;  // m
      if (!on_track && (exit - self.position).norm() < kExitRadius) {
        left_ = true;
        i.active = false;
        return i;
      }
      if (i.recorded) i.recorded->replaying = false;
      i.velocity = arrive(self.position, exit, attr.preferred_speed);
      return i;
    }
    i.teleport = p;
    i.velocity = v;
    return i;
  }

 private:
  bool should_switch(const sim::PersonState& self, const sim::PersonAttributes& attr,
                     const sim::RobotState& robot, const Vec2& recorded_velocity) const {
    const Vec2 d = robot.pose.position() - self.position;
    if (spec_.switch_distance > 0 && d.norm() < spec_.switch_distance) return true;
    if (spec_.switch_ttc <= 0) return false;
    const Vec2 robot_velocity =
        robot.v * Vec2(std::cos(robot.pose.theta), std::sin(robot.pose.theta));
    return sim::time_to_contact(d, robot_velocity - recorded_velocity, attr.radius + robot.radius) <
           spec_.switch_ttc;
  }

  ReplaySpec spec_;
  bool switched_ = false;
  bool left_ = false;  // switched, reached the exit after the recording ended: gone
};

}  // namespace

const std::vector<std::string>& replay_keys() {
  static const std::vector<std::string> keys = {"file", "frame_period", "start_time",
                                                "switch_distance", "switch_ttc"};
  return keys;
}

std::shared_ptr<const Tracks> replay_tracks(const scenarios::Value& file,
                                            const BehaviourSetup& setup) {
  std::filesystem::path path = file.as_string();
  if (path.is_relative() && !setup.base_dir.empty())
    path = std::filesystem::path(setup.base_dir) / path;
  std::string key = path.lexically_normal().string();
  if (setup.track_cache && setup.track_cache->count(key)) return setup.track_cache->at(key);
  // The one reader for outside files; a bad path is reported where file: is written.
  std::string text =
      scenarios::read_named_file(file, path.string(), "", "track file", kMaxOutsideFileBytes);
  auto tracks = std::make_shared<const Tracks>(parse_tracks(text, path.string()));
  if (setup.track_cache) (*setup.track_cache)[key] = tracks;
  return tracks;
}

namespace {

ReplaySpec replay_spec(const scenarios::Component& spec, const BehaviourSetup& setup) {
  const scenarios::Value& p = spec.params;
  std::vector<std::string> keys = replay_keys();
  keys.push_back("id");
  p.check_keys(keys);
  ReplaySpec r;
  r.tracks = replay_tracks(p.required("file"), setup);
  const scenarios::Value& id = p.required("id");
  long long wanted = id.as_int(-1000000000000LL, 1000000000000LL);
  auto it = r.tracks->by_id.find(wanted);
  if (it == r.tracks->by_id.end())
    id.fail("no track with id " + id.scalar + " in " + r.tracks->file);
  r.track = &it->second;
  r.frame_period = p.number("frame_period", 1.0, 1e-6, 1e6);
  r.start_time = p.number("start_time", r.tracks->first_time, -1e12, 1e12);
  r.switch_distance = p.number("switch_distance", 0.0, 0.0, 100.0);
  r.switch_ttc = p.number("switch_ttc", 0.0, 0.0, 3600.0);
  return r;
}

}  // namespace

double polygon_area(const std::vector<Vec2>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return std::abs(a) / 2;
}

std::optional<Vec2> sample_free_point(const std::vector<Vec2>& polygon, double radius,
                                      const sim::StaticMap& map, const std::vector<Disc>& others,
                                      Rng& rng, int tries) {
  if (polygon.size() < 3) return std::nullopt;
  double x0 = polygon[0].x(), x1 = x0, y0 = polygon[0].y(), y1 = y0;
  for (const auto& p : polygon) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  for (int k = 0; k < tries; ++k) {
    Vec2 p(rng.uniform(x0, x1), rng.uniform(y0, y1));
    if (!sim::point_in_polygon(p, polygon) || sim::inside_obstacle(p, map)) continue;
    if (sim::distance_to_map(p, map) < radius) continue;
    bool clear = true;
    for (const auto& d : others) clear = clear && (d.centre - p).norm() >= d.radius + radius;
    if (clear) return p;
  }
  return std::nullopt;
}

std::vector<std::string> behaviour_names() {
  return {"queue", "replay", "stand", "waypoints", "wander"};
}

std::optional<StartState> behaviour_start(const scenarios::Component& spec,
                                          const BehaviourSetup& setup) {
  if (spec.type != "replay") return std::nullopt;
  ReplaySpec r = replay_spec(spec, setup);
  Vec2 p, v;
  bool present = track_state(*r.track, r.start_time, r.frame_period, p, v);
  return StartState{present ? p : r.track->front().position, present};
}

std::unique_ptr<Behaviour> make_behaviour(const scenarios::Component& given,
                                          const BehaviourSetup& setup) {
  scenarios::Component spec = given;
  if (spec.params.is_null()) {  // a bare name: no parameters
    spec.params = scenarios::Value::empty_map();
    spec.params.where = spec.where;
  }
  const scenarios::Value& p = spec.params;
  if (spec.type == "stand") {
    p.check_keys({"heading"});
    std::optional<double> heading;
    if (p.has("heading")) heading = p.number("heading", 0, -10, 10);
    return std::make_unique<StandBehaviour>(heading);
  }
  if (spec.type == "waypoints") {
    p.check_keys({"waypoints", "loop", "tolerance"});
    auto points = p.required("waypoints").as_points();
    if (points.empty()) p.required("waypoints").fail("expected at least one waypoint");
    return std::make_unique<WaypointBehaviour>(points, p.boolean("loop", false),
                                               p.number("tolerance", 0.3, 0.01, 10));
  }
  if (spec.type == "wander") {
    p.check_keys({"region", "pause"});
    std::vector<Vec2> region = setup.default_region;
    if (const scenarios::Value* r = p.find("region")) {
      region = r->as_points();
      if (region.size() < 3) r->fail("expected a polygon of at least 3 points");
    }
    if (region.size() < 3) spec.params.fail("wander needs a region: [[x, y], ...]");
    double pause_min = 0, pause_max = 3;
    if (const scenarios::Value* pause = p.find("pause")) {
      if (pause->is_list()) {
        auto r = pause->as_numbers();
        if (r.size() != 2 || r[0] < 0 || r[1] < r[0] || r[1] > 3600)
          pause->fail("expected a range [lo, hi] of seconds, 0 <= lo <= hi");
        pause_min = r[0];
        pause_max = r[1];
      } else {
        pause_min = pause_max = pause->as_number(0, 3600);
      }
    }
    return std::make_unique<WanderBehaviour>(region, pause_min, pause_max, setup.person_radius);
  }
  if (spec.type == "queue") {
    p.check_keys({"head", "direction", "spacing", "service_time", "exit"});
    const Vec2 head = p.required("head").as_point();
    Vec2 direction = p.has("direction") ? p.required("direction").as_point() : Vec2(-1, 0);
    if (direction.norm() < 1e-9) p.required("direction").fail("expected a non-zero direction");
    direction.normalize();
    const double spacing = p.number("spacing", 0.8, 0.2, 10);
    const double service_time = p.number("service_time", 5.0, 0.0, 3600);
    const Vec2 exit = p.has("exit") ? p.required("exit").as_point()
                                    : Vec2(head + 3.0 * Vec2(-direction.y(), direction.x()));
    std::shared_ptr<QueueState> queue;
    const std::string key = "queue:" + std::to_string(head.x()) + "," + std::to_string(head.y());
    if (setup.shared && setup.shared->count(key)) {
      queue = std::static_pointer_cast<QueueState>(setup.shared->at(key));
    } else {
      queue = std::make_shared<QueueState>();
      queue->head = head;
      queue->direction = direction;
      queue->spacing = spacing;
      queue->service_time = service_time;
      if (setup.shared) (*setup.shared)[key] = queue;
    }
    return std::make_unique<QueueBehaviour>(queue, exit);
  }
  if (spec.type == "replay") return std::make_unique<ReplayBehaviour>(replay_spec(spec, setup));
  std::string known;
  for (const auto& n : behaviour_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(spec.where, "unknown behaviour '" + spec.type + "' (known: " + known + ")");
}

}  // namespace socnav::agents
