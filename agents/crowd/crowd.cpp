#include "agents/crowd/crowd.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "agents/crowd/groups.h"

namespace socnav::agents {

struct Crowd::Person {
  std::unique_ptr<Behaviour> behaviour;
  Reaction reaction{ReactionKind::kRegular, {}};
  int source = -1;  // index into sources_, -1 when not pooled
};

struct Crowd::Source {
  std::vector<sim::Vec2> region;
  std::vector<sim::Vec2> sink;  // empty: people stay
  double rate = 0.5;            // people per second (Poisson arrivals)
  scenarios::Component behaviour;
  std::vector<size_t> pool;  // person indices
  double next_arrival = 0;   // s
  Rng rng;
};

scenarios::Component component_from(const scenarios::Value& v, const std::string& default_type) {
  scenarios::Component c;
  c.where = v.where;
  c.type = default_type;
  c.params = scenarios::Value::empty_map();
  c.params.where = v.where;
  c.params.path = v.path;
  if (v.is_null()) return c;
  if (v.is_scalar()) {
    c.type = v.as_string();
    return c;
  }
  if (!v.is_map()) v.fail("expected a name or a map with 'type'");
  c.params = v;
  if (const scenarios::Value* t = v.find("type")) c.type = t->as_string();
  auto& m = c.params.map;
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first == "type") {
      m.erase(it);
      break;
    }
  }
  return c;
}

namespace {

std::vector<sim::Vec2> region_of(const scenarios::Value& v) {
  auto points = v.as_points();
  if (points.size() < 3) v.fail("expected a polygon of at least 3 points");
  if (polygon_area(points) < 1e-6) v.fail("the polygon has no area");
  return points;
}

sim::Vec2 centroid(const std::vector<sim::Vec2>& poly) {
  sim::Vec2 c(0, 0);
  for (const auto& p : poly) c += p;
  return c / static_cast<double>(poly.size());
}

// Where a new person first looks: the first waypoint when there is one, else the robot.
double initial_heading(const scenarios::Component& behaviour, sim::Vec2 start, sim::Vec2 robot) {
  sim::Vec2 look = robot;
  if (const auto* w = behaviour.params.find("waypoints"); w && w->is_list() && !w->list.empty()) {
    look = w->list.front().as_point();
  } else if (const auto* h = behaviour.params.find("head"); h && behaviour.type == "queue") {
    look = h->as_point();
  }
  sim::Vec2 d = look - start;
  return d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
}

}  // namespace

Crowd::Crowd(const scenarios::Scenario& scenario, std::uint64_t seed)
    : scenario_(scenario), rng_(derive_seed(seed, "crowd")) {
  Rng attribute_rng(derive_seed(seed, "attributes"));
  {  // Check the crowd's distributions even when no person uses them (own stream: no shift).
    Rng check_rng(0);
    sample_attributes(scenario.crowd.attributes, scenarios::Value{}, check_rng);
  }
  for (const auto& spec : scenario.crowd.people) {
    if (spec.group >= 0) {
      const scenarios::Value& groups = scenario.crowd.groups;
      size_t count = groups.is_list() ? groups.list.size() : 0;
      if (static_cast<size_t>(spec.group) >= count) {
        throw InputError(spec.where, "group " + std::to_string(spec.group) +
                                         " does not exist (crowd.groups has " +
                                         std::to_string(count) + ")");
      }
    }
    add_person(spec.behaviour, spec.reaction, spec.where, spec.attributes, spec.start,
               spec.heading_given ? std::optional<double>(spec.heading) : std::nullopt, spec.group,
               attribute_rng);
  }

  // Group formations replace their members' behaviours.
  const scenarios::Value& groups = scenario.crowd.groups;
  if (!groups.is_null() && !groups.is_list()) groups.fail("expected a list of groups");
  for (size_t g = 0; g < groups.list.size(); ++g) {
    std::vector<size_t> members;
    std::vector<sim::Vec2> starts;
    for (size_t i = 0; i < scenario.crowd.people.size(); ++i) {
      if (scenario.crowd.people[i].group == static_cast<int>(g)) {
        members.push_back(i);
        starts.push_back(scenario.crowd.people[i].start);
      }
    }
    GroupPlan plan = make_group(groups.list[g], members, starts);
    double widest = 0;
    for (size_t k = 0; k < members.size(); ++k) {
      people_[members[k]].behaviour = std::move(plan.behaviours[k]);
      if (!scenario.crowd.people[members[k]].heading_given)
        initial_[members[k]].heading = plan.headings[k];
      widest = std::max(widest, attributes_[members[k]].radius);
    }
    if (plan.o_space)
      for (size_t m : members) standing_group_.push_back(m);
    if (plan.o_space && !members.empty()) {
      CrowdAgent zone;
      zone.is_zone = true;
      zone.group = static_cast<int>(g);
      zone.position = plan.o_space->centre;
      // Passers-by walk around the whole formation (o-space and the members on its rim), not
      // between the members.
      zone.radius = plan.o_space->radius + widest;
      zone.max_speed = 0;
      zones_.push_back(zone);
    }
  }

  add_spawns(seed, attribute_rng);
  model_ = make_crowd_model(scenario.crowd.model, scenario.map);
}

Crowd::~Crowd() = default;

bool Crowd::kinematic() const { return model_->kinematic(); }

BehaviourSetup Crowd::behaviour_setup(double person_radius) {
  BehaviourSetup setup;
  setup.base_dir = std::filesystem::path(scenario_.source_file).parent_path().string();
  setup.person_radius = person_radius;
  setup.shared = &shared_;
  setup.track_cache = &tracks_;
  return setup;
}

void Crowd::add_person(const scenarios::Component& behaviour, const std::string& reaction,
                       const SourceLocation& where, const scenarios::Value& overrides,
                       sim::Vec2 start, std::optional<double> heading, int group,
                       Rng& attribute_rng, const sim::PersonAttributes* drawn) {
  const size_t index = people_.size();
  attributes_.push_back(
      drawn ? *drawn : sample_attributes(scenario_.crowd.attributes, overrides, attribute_rng));
  attributes_.back().reaction = reaction;
  BehaviourSetup setup = behaviour_setup(attributes_.back().radius);
  Person person;
  person.behaviour = make_behaviour(behaviour, setup);
  person.reaction = Reaction(parse_reaction(reaction, where),
                             perception_from(scenario_.crowd.attributes, overrides));
  people_.push_back(std::move(person));

  sim::PersonState p;
  p.id = static_cast<int>(index);
  p.position = start;
  if (auto s = behaviour_start(behaviour, setup)) {
    p.position = s->position;
    p.active = s->active;
  }
  p.heading =
      heading ? *heading : initial_heading(behaviour, p.position, scenario_.robot.start.position());
  p.group = group;
  initial_.push_back(p);
}

void Crowd::add_spawns(std::uint64_t seed, Rng& attribute_rng) {
  const scenarios::Value& spawns = scenario_.crowd.spawns;
  if (spawns.is_null()) return;
  if (!spawns.is_list()) spawns.fail("expected a list of spawn blocks");
  Rng place_rng(derive_seed(seed, "crowd/spawn"));
  // Everyone placed so far (and the robot) must stay clear of new people.
  std::vector<Disc> placed;
  placed.push_back({scenario_.robot.start.position(), scenario_.robot.radius});
  for (size_t i = 0; i < initial_.size(); ++i)
    placed.push_back({initial_[i].position, attributes_[i].radius});

  for (size_t k = 0; k < spawns.list.size(); ++k) {
    const scenarios::Value& s = spawns.list[k];
    if (!s.is_map())
      s.fail("expected a spawn block {region: ..., count: N} or {type: source, ...}");
    const std::string type = s.string("type", "region");
    if (type == "replay") {
      const size_t first = people_.size();
      add_replay_spawn(s, attribute_rng);
      for (size_t i = first; i < people_.size(); ++i)
        if (initial_[i].active) placed.push_back({initial_[i].position, attributes_[i].radius});
      continue;
    }
    const std::vector<sim::Vec2> region = region_of(s.required("region"));
    const scenarios::Value* b = s.find("behaviour");
    scenarios::Component behaviour = component_from(b ? *b : scenarios::Value{}, "stand");
    const std::string reaction = s.string("reaction", "regular");
    scenarios::Value overrides;
    if (const scenarios::Value* a = s.find("attributes")) overrides = *a;
    if (behaviour.type == "wander" && !behaviour.params.has("region")) {
      // A spawn's wanderers roam the spawn region.
      scenarios::Value r = s.required("region");
      r.path = behaviour.params.path + ".region";
      behaviour.params.map.emplace_back("region", r);
    }

    if (type == "region") {
      s.check_keys({"type", "region", "count", "density", "behaviour", "reaction", "attributes"});
      if (s.has("count") == s.has("density")) s.fail("give exactly one of 'count' and 'density'");
      long long count = s.has("count")
                            ? s.integer("count", 0, 0, 100000)
                            : std::llround(s.number("density", 0, 0, 10) * polygon_area(region));
      if (count > 100000) {  // the bound on count:, for density: too (area <= (2e6 m)^2)
        s.required("density").fail(
            "density over this region's " + std::to_string(std::llround(polygon_area(region))) +
            " m^2 gives " + std::to_string(count) + " people, more than 100000");
      }
      for (long long n = 0; n < count; ++n) {
        sim::PersonAttributes probe =
            sample_attributes(scenario_.crowd.attributes, overrides, attribute_rng);
        auto spot = sample_free_point(region, probe.radius, scenario_.map, placed, place_rng, 500);
        if (!spot) {
          s.required("region").fail("could not place person " + std::to_string(n + 1) + " of " +
                                    std::to_string(count) +
                                    " without overlap: the region is too small or too crowded");
        }
        add_person(behaviour, reaction, s.where, overrides, *spot, std::nullopt, -1, attribute_rng,
                   &probe);
        placed.push_back({*spot, probe.radius});
      }
    } else if (type == "source") {
      s.check_keys(
          {"type", "region", "rate", "max", "behaviour", "sink", "reaction", "attributes"});
      Source src;
      src.region = region;
      src.rate = s.number("rate", 0.5, 1e-6, 1000);
      if (const scenarios::Value* sink = s.find("sink")) src.sink = region_of(*sink);
      if (!b && !src.sink.empty()) {
        // By default a source's people walk to its sink.
        scenarios::Value wp = scenarios::Value::empty_map();
        behaviour = component_from(wp, "waypoints");
        scenarios::Value list;
        list.kind = scenarios::Value::Kind::kList;
        const sim::Vec2 c = centroid(src.sink);
        for (double x : {c.x(), c.y()}) {
          scenarios::Value n;
          n.kind = scenarios::Value::Kind::kScalar;
          n.scalar = std::to_string(x);
          list.list.push_back(n);
        }
        scenarios::Value points;
        points.kind = scenarios::Value::Kind::kList;
        points.list.push_back(list);
        behaviour.params.map.emplace_back("waypoints", points);
      }
      src.behaviour = behaviour;
      src.rng = Rng(derive_seed(seed, "crowd/source/" + std::to_string(k)));
      src.next_arrival = 0;  // the first person appears at once
      const long long max = s.integer("max", 20, 1, 10000);
      const sim::Vec2 parked = centroid(region);
      for (long long n = 0; n < max; ++n) {
        src.pool.push_back(people_.size());
        add_person(behaviour, reaction, s.where, overrides, parked, std::nullopt, -1,
                   attribute_rng);
        people_.back().source = static_cast<int>(sources_.size());
        initial_.back().active = false;
      }
      sources_.push_back(std::move(src));
    } else {
      s.required("type").fail("unknown spawn type '" + type + "' (known: region, replay, source)");
    }
  }
}

// One replayed person per track id of the file (or per id of `ids`), each exactly as a person
// with `behaviour: {type: replay, id: ...}` and the block's other keys.
void Crowd::add_replay_spawn(const scenarios::Value& s, Rng& attribute_rng) {
  std::vector<std::string> keys = replay_keys();
  for (const char* k : {"type", "ids", "reaction", "attributes"}) keys.push_back(k);
  s.check_keys(keys);
  const scenarios::Value& file = s.required("file");
  std::shared_ptr<const Tracks> tracks = replay_tracks(file, behaviour_setup(0.25));
  std::vector<scenarios::Value> ids;  // each read by the behaviour: an unknown id fails there
  if (const scenarios::Value* given = s.find("ids")) {
    if (!given->is_list() || given->list.empty())
      given->fail("expected a non-empty list of track ids");
    std::vector<long long> seen;
    for (const auto& id : given->list) {
      long long n = id.as_int(-1000000000000LL, 1000000000000LL);
      if (std::find(seen.begin(), seen.end(), n) != seen.end())
        id.fail("id " + id.scalar + " is listed twice");
      seen.push_back(n);
      ids.push_back(id);
    }
  } else {
    for (const auto& [n, track] : tracks->by_id) {
      scenarios::Value id;
      id.kind = scenarios::Value::Kind::kScalar;
      id.scalar = std::to_string(n);
      id.where = file.where;
      id.path = s.path + ".id";
      ids.push_back(id);
    }
  }
  scenarios::Component behaviour;
  behaviour.type = "replay";
  behaviour.where = s.where;
  behaviour.params = scenarios::Value::empty_map();
  behaviour.params.where = s.where;
  behaviour.params.path = s.path;
  for (const auto& key : replay_keys())
    if (const scenarios::Value* v = s.find(key)) behaviour.params.map.emplace_back(key, *v);
  behaviour.params.map.emplace_back("id", scenarios::Value{});
  const std::string reaction = s.string("reaction", "regular");
  scenarios::Value overrides;
  if (const scenarios::Value* a = s.find("attributes")) overrides = *a;
  for (const auto& id : ids) {
    behaviour.params.map.back().second = id;
    add_person(behaviour, reaction, s.where, overrides, sim::Vec2(0, 0), std::nullopt, -1,
               attribute_rng);
  }
}

void Crowd::run_sources(const sim::Snapshot& snap, CrowdCommand& cmd, std::vector<bool>& fresh) {
  for (auto& src : sources_) {
    // Sinks remove the people who reached them; their slots become free again.
    for (size_t i : src.pool) {
      if (snap.people[i].active && !src.sink.empty() &&
          sim::point_in_polygon(snap.people[i].position, src.sink)) {
        cmd.active[i] = false;
      }
    }
    while (snap.t + 1e-9 >= src.next_arrival) {
      size_t slot = src.pool.size();
      for (size_t k = 0; k < src.pool.size() && slot == src.pool.size(); ++k) {
        const size_t i = src.pool[k];  // free: absent now and not just removed by the sink
        if (!cmd.active[i] && !snap.people[i].active) slot = k;
      }
      if (slot == src.pool.size()) break;  // all out: wait for a free slot
      std::vector<Disc> others{{snap.robot.pose.position(), snap.robot.radius}};
      for (size_t j = 0; j < snap.people.size(); ++j)
        if (cmd.active[j]) others.push_back({snap.people[j].position, attributes_[j].radius});
      const size_t i = src.pool[slot];
      auto spot =
          sample_free_point(src.region, attributes_[i].radius, scenario_.map, others, src.rng, 30);
      if (!spot) break;  // no room now: try again next step
      BehaviourSetup setup = behaviour_setup(attributes_[i].radius);
      people_[i].behaviour = make_behaviour(src.behaviour, setup);  // fresh state per visit
      cmd.active[i] = true;
      cmd.teleport[i] = *spot;
      cmd.velocity[i] = sim::Vec2(0, 0);
      cmd.heading[i] = initial_heading(src.behaviour, *spot, snap.robot.pose.position());
      fresh[i] = true;
      src.next_arrival += -std::log(1.0 - src.rng.uniform()) / src.rate;
    }
  }
}

CrowdCommand Crowd::step(const sim::Snapshot& snapshot, double dt) {
  const size_t n = snapshot.people.size();
  CrowdCommand cmd;
  cmd.velocity.assign(n, sim::Vec2(0, 0));
  cmd.active.resize(n);
  cmd.teleport.assign(n, std::nullopt);
  cmd.heading.assign(n, std::nullopt);
  for (size_t i = 0; i < n; ++i) cmd.active[i] = snapshot.people[i].active;
  std::vector<bool> fresh(n, false);
  run_sources(snapshot, cmd, fresh);
  recorded_.clear();

  std::vector<Intent> intents(n);
  agents_.assign(n + 1 + zones_.size(), CrowdAgent{});
  for (size_t i = 0; i < n; ++i) {
    const sim::PersonState& p = snapshot.people[i];
    CrowdAgent& a = agents_[i];
    a.position = p.position;
    a.velocity = p.velocity;
    a.radius = attributes_[i].radius;
    a.max_speed = std::max(0.1, 1.5 * attributes_[i].preferred_speed);
    a.preferred_speed = attributes_[i].preferred_speed;
    a.group = p.group;
    a.group_forces =
        std::find(standing_group_.begin(), standing_group_.end(), i) == standing_group_.end();
    a.ignores_robot = people_[i].reaction.ignores_robot();
    // Pooled people are asked only while present; everyone else always (replay decides itself
    // when its person is present).
    const bool ask = !fresh[i] && (people_[i].source < 0 || (p.active && cmd.active[i]));
    a.active = ask && p.active;
    if (!ask) continue;
    BehaviourContext ctx{snapshot, scenario_.map, dt, rng_, i};
    Intent& in = intents[i];
    in = people_[i].behaviour->intent(p, attributes_[i], ctx);
    people_[i].reaction.apply(p, attributes_[i], snapshot.robot, scenario_.map, snapshot.t, in);
    if (in.recorded) {
      recorded_.push_back(*in.recorded);
      recorded_.back().person = static_cast<int>(i);
    }
    cmd.active[i] = in.active;
    a.preferred_velocity = in.active ? in.velocity : sim::Vec2(0, 0);
  }
  CrowdAgent& robot = agents_[n];  // others avoid the robot; it is never moved by the crowd
  robot.is_robot = true;
  robot.position = snapshot.robot.pose.position();
  robot.velocity = snapshot.robot.v * sim::Vec2(std::cos(snapshot.robot.pose.theta),
                                                std::sin(snapshot.robot.pose.theta));
  robot.radius = snapshot.robot.radius;
  for (size_t z = 0; z < zones_.size(); ++z) agents_[n + 1 + z] = zones_[z];

  model_->compute(agents_, dt, velocities_);

  for (size_t i = 0; i < n; ++i) {
    if (fresh[i]) continue;  // spawned this step: placed by run_sources
    const Intent& in = intents[i];
    cmd.heading[i] = in.heading;
    if (!cmd.active[i] || !agents_[i].active) {
      cmd.velocity[i] = sim::Vec2(0, 0);
      if (in.teleport && cmd.active[i]) cmd.teleport[i] = in.teleport;
      continue;
    }
    if (in.teleport) {  // replay: the track, not the crowd model
      cmd.teleport[i] = in.teleport;
      cmd.velocity[i] = in.velocity;
      continue;
    }
    cmd.velocity[i] = velocities_[i];
    if (model_->kinematic()) cmd.teleport[i] = snapshot.people[i].position + dt * cmd.velocity[i];
  }
  return cmd;
}

}  // namespace socnav::agents
