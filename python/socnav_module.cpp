// The `socnav` Python module (pybind11): a thin layer over the C++ libraries. Env drives one
// sim::Episode through its split step (sense -> [Python picks the action] -> decide -> act), the
// action going through the same parser, planner and controller as every policy; VectorEnv steps
// many on C++ threads; sweep() runs Python functions as policies inside sim::run_sweep; results()
// reads results.sqlite through sim::read_results. The pure-Python part (socnav/__init__.py)
// only turns these dicts into gymnasium spaces and pandas DataFrames when those are importable.
// docs/python.md describes the API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <condition_variable>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "agents/policies/baselines.h"
#include "model/esocialnav.h"
#include "render/ego_renderer.h"
#include "render/topdown.h"
#include "scenarios/library.h"
#include "scenarios/suite.h"
#include "sim/cli/frame_renderer.h"
#include "common/input_error.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "sim/results_db.h"
#include "sim/sweep.h"

namespace py = pybind11;
using namespace socnav;

namespace {

constexpr const char* kEnvPolicyName = "python";

// ---------------------------------------------------------------- actions (Python -> Decision)

// An answer sentence, an action dict {"maneuver", "speed", "target"} or a (v, w) pair becomes
// the Decision a policy would return: sentences and dicts are planned and tracked like every
// policy's action, (v, w) goes straight to the robot (Decision::direct_velocity, as the
// social-force and orca baselines do). Bad actions raise ValueError with the reason.
agents::Decision decision_from_action(py::handle action, const scenarios::Scenario& scenario) {
  agents::Decision d;
  if (py::isinstance<py::str>(action)) {
    const std::string text = action.cast<std::string>();
    agents::ParseResult p = agents::parse_action(text);
    if (!p.ok) throw py::value_error("action sentence " + py::repr(action).cast<std::string>() +
                                     " does not parse: " + p.status);
    d.text = text;
    d.action = p.action;
    return d;
  }
  if (py::isinstance<py::dict>(action)) {
    py::dict dict = action.cast<py::dict>();
    std::string maneuver, speed = "none";
    for (auto [k, v] : dict) {
      const std::string key = py::str(k);
      if (key != "maneuver" && key != "speed" && key != "target")
        throw py::value_error("action dict: unknown key '" + key +
                              "' (known: maneuver, speed, target)");
      if (!py::isinstance<py::str>(v))
        throw py::value_error("action dict: '" + key + "' must be a string");
    }
    if (!dict.contains("maneuver")) throw py::value_error("action dict needs 'maneuver'");
    maneuver = dict["maneuver"].cast<std::string>();
    if (dict.contains("speed")) speed = dict["speed"].cast<std::string>();
    for (auto& c : maneuver)
      if (c == ' ' || c == '-') c = '_';
    if (!agents::maneuver_from_string(maneuver, d.action.maneuver)) {
      std::string known;
      for (int m = 0; m < agents::kManeuverCount; ++m)
        known += std::string(known.empty() ? "" : ", ") +
                 agents::to_string(static_cast<agents::Maneuver>(m));
      throw py::value_error("action dict: unknown maneuver '" + maneuver + "' (known: " + known +
                            ")");
    }
    if (!agents::speed_from_string(speed, d.action.speed))
      throw py::value_error("action dict: unknown speed '" + speed +
                            "' (known: none, slow, moderate, fast)");
    if (!agents::has_speed(d.action.maneuver)) d.action.speed = agents::Speed::kNone;
    if (dict.contains("target")) d.action.target = dict["target"].cast<std::string>();
    d.text = agents::format_action(d.action);
    return d;
  }
  // (v, w): any sequence or array of two numbers.
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(action);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.size() != 2 || (a.ndim() != 1 && a.ndim() != 0)) {
    throw py::value_error("action must be an answer sentence (str), an action dict or (v, w); got " +
                          py::repr(action).cast<std::string>());
  }
  const double v = a.at(0), w = a.at(1);
  if (!std::isfinite(v) || !std::isfinite(w))
    throw py::value_error("action (v, w) must be finite, got (" + std::to_string(v) + ", " +
                          std::to_string(w) + ")");
  d.direct_velocity = true;
  d.v = v;
  d.w = w;
  d.action = agents::action_from_velocity(v, w, scenario.decision_period);
  d.text = agents::format_action(d.action);
  return d;
}

// ---------------------------------------------------------------- observations (C++ -> Python)

constexpr int kRobotFields = 5;   // x, y, theta, v, w (m, m, rad, m/s, rad/s), world frame
constexpr int kPeopleFields = 7;  // x, y, vx, vy, heading, radius, active (world frame)

void fill_robot(const sim::Snapshot& s, double* out) {
  out[0] = s.robot.pose.x;
  out[1] = s.robot.pose.y;
  out[2] = s.robot.pose.theta;
  out[3] = s.robot.v;
  out[4] = s.robot.w;
}

// Goal in the robot frame: x forward, y left (m).
void fill_goal(const sim::Snapshot& s, const scenarios::Scenario& sc, double* out) {
  const sim::Vec2 d = sc.robot.goal - s.robot.pose.position();
  const double c = std::cos(s.robot.pose.theta), n = std::sin(s.robot.pose.theta);
  out[0] = c * d.x() + n * d.y();
  out[1] = -n * d.x() + c * d.y();
}

py::array_t<double> people_array(const sim::Snapshot& s) {
  py::array_t<double> a({static_cast<py::ssize_t>(s.people.size()),
                         static_cast<py::ssize_t>(kPeopleFields)});
  auto m = a.mutable_unchecked<2>();
  for (size_t i = 0; i < s.people.size(); ++i) {
    const auto& p = s.people[i];
    const py::ssize_t r = static_cast<py::ssize_t>(i);
    m(r, 0) = p.position.x();
    m(r, 1) = p.position.y();
    m(r, 2) = p.velocity.x();
    m(r, 3) = p.velocity.y();
    m(r, 4) = p.heading;
    m(r, 5) = i < s.attributes.size() ? s.attributes[i].radius : 0.0;
    m(r, 6) = p.active ? 1.0 : 0.0;
  }
  return a;
}

py::array_t<std::uint8_t> image_array(const Image& img) {
  py::array_t<std::uint8_t> a({img.height, img.width, 3});
  if (!img.rgb.empty()) std::memcpy(a.mutable_data(), img.rgb.data(), img.rgb.size());
  return a;
}

Image image_from_array(py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> a) {
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw py::value_error("image must be an HxWx3 uint8 array");
  Image img;
  img.height = static_cast<int>(a.shape(0));
  img.width = static_cast<int>(a.shape(1));
  img.rgb.assign(a.data(), a.data() + a.size());
  return img;
}

// The observation dict of Env, VectorEnv (batched) and Python sweep policies. `perceived`: what
// the robot's detector reports (robot.perception), given to sweep policies as obs["people"].
py::dict make_obs(const sim::Snapshot& s, const scenarios::Scenario& sc, const Image* frame,
                  const sim::Snapshot* perceived = nullptr) {
  py::dict obs;
  if (frame && !frame->empty()) obs["image"] = image_array(*frame);
  py::array_t<double> robot(kRobotFields), goal(2);
  fill_robot(s, robot.mutable_data());
  fill_goal(s, sc, goal.mutable_data());
  obs["robot"] = robot;
  obs["goal"] = goal;
  obs["t"] = s.t;
  py::dict privileged;
  privileged["people"] = people_array(s);
  obs["privileged"] = privileged;
  if (perceived) obs["people"] = people_array(*perceived);
  return obs;
}

// ---------------------------------------------------------------- Env core (no Python inside)

// The Env's policy: hands the episode the action Python chose (set before decide()).
class ExternalPolicy : public agents::Policy {
 public:
  explicit ExternalPolicy(bool image) : image_(image) {}
  std::string name() const override { return kEnvPolicyName; }
  bool needs_image() const override { return image_; }
  agents::Decision decide(const agents::Observation&) override { return pending; }
  agents::Decision pending;

 private:
  bool image_;
};

// CrowdNav's reward (crowd_sim.py step(), env.config [reward]), per env step: collision first,
// then reaching the goal, then discomfort (dmin - d) * factor * dt when the closest surface
// distance dmin over the step is below d.
struct RewardParams {
  double success = 1.0;
  double collision = -0.25;
  double discomfort_dist = 0.2;      // m
  double discomfort_factor = 0.5;
};

struct StepOut {
  double reward = 0;
  bool terminated = false, truncated = false;
  double dmin = std::numeric_limits<double>::infinity();  // m, closest surface distance
  bool collision = false;
};

struct EnvConfig {
  bool render = true;
  double max_time = 0;  // s; <= 0: the scenario's
  std::string planner = agents::kDefaultPlanner;
  RewardParams reward;
};

class EnvCore {
 public:
  EnvCore(std::shared_ptr<const scenarios::Scenario> scenario, std::uint64_t seed, EnvConfig cfg)
      : scenario_(std::move(scenario)), cfg_(std::move(cfg)), seed_(seed) {}

  // Gymnasium: a seed re-seeds; without one the next episode takes the next seed.
  void reset(std::optional<std::uint64_t> seed) {
    if (seed) seed_ = *seed;
    else if (resets_ > 0) seed_ += 1;
    ++resets_;
    sim::RunOptions o;
    o.policy = kEnvPolicyName;
    o.seed = seed_;
    o.max_time = cfg_.max_time;
    o.planner = cfg_.planner;
    if (cfg_.render) o.render_frame = cli::default_frame_renderer(seed_);
    const bool render = cfg_.render;
    policy_ = nullptr;
    o.make_policy = [this, render] {
      auto p = std::make_unique<ExternalPolicy>(render);
      policy_ = p.get();
      return p;
    };
    episode_.reset();
    episode_ = std::make_unique<sim::Episode>(*scenario_, o);
    cursor_ = 0;
    event_cursor_ = 0;
    frame_ = &episode_->sense();
  }

  StepOut step(const agents::Decision& decision) {
    if (!episode_) throw std::logic_error("call reset() before step()");
    if (episode_->done()) throw std::logic_error("the episode is over: call reset()");
    event_cursor_ = episode_->log().events.size();
    policy_->pending = decision;
    episode_->decide();
    do episode_->act();
    while (!episode_->done() && !episode_->decision_due());
    if (!episode_->done()) frame_ = &episode_->sense();
    return score();
  }

  bool started() const { return episode_ != nullptr; }
  bool done() const { return episode_ && episode_->done(); }
  const sim::Episode& episode() const { return *episode_; }
  const scenarios::Scenario& scenario() const { return *scenario_; }
  const std::shared_ptr<const scenarios::Scenario>& scenario_ptr() const { return scenario_; }
  const Image& frame() const { return *frame_; }
  std::uint64_t seed() const { return seed_; }
  size_t event_cursor() const { return event_cursor_; }
  const EnvConfig& config() const { return cfg_; }

 private:
  StepOut score() {
    const sim::EpisodeLog& log = episode_->log();
    const RewardParams& r = cfg_.reward;
    StepOut out;
    const double t0 = cursor_ == 0 ? 0.0 : log.steps[cursor_ - 1].t;
    const double t1 = log.steps.back().t;
    for (size_t i = cursor_; i < log.steps.size(); ++i) {
      const auto& st = log.steps[i];
      for (size_t k = 0; k < st.people.size(); ++k) {
        if (!st.people[k].active) continue;
        const double radius = k < log.attributes.size() ? log.attributes[k].radius : 0.0;
        out.dmin = std::min(out.dmin, (st.people[k].position - st.robot.pose.position()).norm() -
                                          st.robot.radius - radius);
      }
    }
    for (size_t e = event_cursor_; e < log.events.size(); ++e) {
      const auto k = log.events[e].kind;
      if (k == sim::EventKind::kCollisionPerson || k == sim::EventKind::kCollisionWall)
        out.collision = true;
    }
    cursor_ = log.steps.size();
    if (out.collision) out.reward = r.collision;
    else if (log.outcome == sim::Outcome::kSuccess) out.reward = r.success;
    else if (out.dmin < r.discomfort_dist)
      out.reward = (out.dmin - r.discomfort_dist) * r.discomfort_factor * (t1 - t0);
    if (episode_->done()) {
      const bool timeout = !log.events.empty() && log.events.back().kind == sim::EventKind::kTimeout;
      out.truncated = timeout;
      out.terminated = !timeout;
    }
    return out;
  }

  std::shared_ptr<const scenarios::Scenario> scenario_;
  EnvConfig cfg_;
  std::uint64_t seed_;
  long resets_ = 0;
  std::unique_ptr<sim::Episode> episode_;
  ExternalPolicy* policy_ = nullptr;
  const Image* frame_ = nullptr;
  size_t cursor_ = 0, event_cursor_ = 0;
};

// ---------------------------------------------------------------- Python-facing helpers

std::shared_ptr<const scenarios::Scenario> to_scenario(py::handle h) {
  if (py::isinstance<scenarios::Scenario>(h))
    return std::make_shared<const scenarios::Scenario>(h.cast<const scenarios::Scenario&>());
  if (py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(h));
    py::gil_scoped_release release;
    return std::make_shared<const scenarios::Scenario>(scenarios::load_scenario(path));
  }
  throw py::type_error("scenario must be a socnav.Scenario or a path to a scenario YAML file");
}

// camera={"width", "height", "hfov", "pitch", "mount_height", "noise"} over the scenario's.
void apply_camera(scenarios::Scenario& sc, py::handle camera) {
  if (camera.is_none()) return;
  py::dict d = camera.cast<py::dict>();
  auto& c = sc.robot.camera;
  for (auto [k, v] : d) {
    const std::string key = py::str(k);
    if (key == "width" || key == "height") {
      const long n = v.cast<long>();
      if (n < 16 || n > 4096) throw py::value_error("camera " + key + " must be 16..4096 px");
      (key == "width" ? c.image_width : c.image_height) = static_cast<int>(n);
    } else if (key == "hfov") {
      const double x = v.cast<double>();
      if (!(x > 0.05 && x < 3.1)) throw py::value_error("camera hfov must be in (0.05, 3.1) rad");
      c.hfov = x;
    } else if (key == "pitch") {
      const double x = v.cast<double>();
      if (!(std::abs(x) < 1.5)) throw py::value_error("camera pitch must be within +-1.5 rad");
      c.pitch = x;
    } else if (key == "mount_height") {
      const double x = v.cast<double>();
      if (!(x > 0 && x < 10)) throw py::value_error("camera mount_height must be in (0, 10) m");
      c.mount_height = x;
    } else if (key == "noise") {
      c.noise = v.cast<bool>();
    } else {
      throw py::value_error("camera: unknown key '" + key +
                            "' (known: width, height, hfov, pitch, mount_height, noise)");
    }
  }
}

RewardParams to_reward(py::handle h) {
  RewardParams r;
  if (h.is_none()) return r;
  for (auto [k, v] : h.cast<py::dict>()) {
    const std::string key = py::str(k);
    const double x = v.cast<double>();
    if (!std::isfinite(x)) throw py::value_error("reward " + key + " must be finite");
    if (key == "success") r.success = x;
    else if (key == "collision") r.collision = x;
    else if (key == "discomfort_dist") r.discomfort_dist = x;
    else if (key == "discomfort_factor") r.discomfort_factor = x;
    else
      throw py::value_error("reward: unknown key '" + key +
                            "' (known: success, collision, discomfort_dist, discomfort_factor)");
  }
  return r;
}

py::dict space_description(const scenarios::Scenario& sc, bool render) {
  const double inf = std::numeric_limits<double>::infinity();
  auto box = [](py::object low, py::object high, py::tuple shape, const char* dtype) {
    py::dict b;
    b["type"] = "Box";
    b["low"] = low;
    b["high"] = high;
    b["shape"] = shape;
    b["dtype"] = dtype;
    return b;
  };
  py::dict obs;
  if (render)
    obs["image"] = box(py::int_(0), py::int_(255),
                       py::make_tuple(sc.robot.camera.image_height, sc.robot.camera.image_width, 3),
                       "uint8");
  obs["robot"] = box(py::float_(-inf), py::float_(inf), py::make_tuple(kRobotFields), "float64");
  obs["goal"] = box(py::float_(-inf), py::float_(inf), py::make_tuple(2), "float64");
  obs["t"] = box(py::float_(0.0), py::float_(inf), py::make_tuple(), "float64");
  py::dict people = box(py::float_(-inf), py::float_(inf), py::make_tuple(-1, kPeopleFields),
                        "float64");
  obs["privileged"] = py::dict(py::arg("people") = people);
  py::dict act = box(py::cast(std::vector<double>{-sc.robot.max_speed, -sc.robot.max_angular_speed}),
                     py::cast(std::vector<double>{sc.robot.max_speed, sc.robot.max_angular_speed}),
                     py::make_tuple(2), "float64");
  std::vector<std::string> maneuvers;
  for (int m = 0; m < agents::kManeuverCount; ++m)
    maneuvers.push_back(agents::to_string(static_cast<agents::Maneuver>(m)));
  act["maneuvers"] = maneuvers;
  act["speeds"] = std::vector<std::string>{"none", "slow", "moderate", "fast"};
  py::dict out;
  out["observation"] = obs;
  out["action"] = act;
  return out;
}

py::list events_since(const sim::EpisodeLog& log, size_t from) {
  py::list out;
  for (size_t e = from; e < log.events.size(); ++e) {
    py::dict d;
    d["t"] = log.events[e].t;
    d["kind"] = sim::to_string(log.events[e].kind);
    d["other"] = log.events[e].other;
    d["robot_at_fault"] = log.events[e].robot_at_fault;
    out.append(d);
  }
  return out;
}

py::dict metrics_dict(const eval::MetricValues& m) {
  py::dict d;
  for (const auto& [k, v] : m) d[py::str(k)] = v;
  return d;
}

// info of reset()/step(): time, seed, outcome, the last decision and the new events; at the end
// of an episode its metrics (the socnav profile, as `socnav run` reports them).
py::dict make_info(const EnvCore& core, const StepOut* out) {
  const sim::Episode& ep = core.episode();
  const sim::EpisodeLog& log = ep.log();
  py::dict info;
  info["t"] = ep.snapshot().t;
  info["seed"] = core.seed();
  info["outcome"] = sim::to_string(log.outcome);
  if (out) {
    info["dmin"] = out->dmin;
    info["collision"] = out->collision;
    info["events"] = events_since(log, core.event_cursor());
    if (!log.decisions.empty()) {
      const auto& d = log.decisions.back();
      info["decision"] = py::dict(py::arg("text") = d.text, py::arg("action") = d.action,
                                  py::arg("plan_status") = d.plan_status);
    }
    if (ep.done()) {
      eval::EpisodeInfo ei = sim::episode_info(core.scenario());
      if (core.config().max_time > 0) ei.time_limit = core.config().max_time;
      info["metrics"] = metrics_dict(eval::compute_metrics(log, ei));
    }
  }
  return info;
}

class PyEnv {
 public:
  PyEnv(py::handle scenario, std::uint64_t seed, bool render, py::handle camera, double max_time,
        const std::string& planner, py::handle reward) {
    auto sc = to_scenario(scenario);
    if (!camera.is_none()) {
      auto copy = std::make_shared<scenarios::Scenario>(*sc);
      apply_camera(*copy, camera);
      sc = copy;
    }
    EnvConfig cfg;
    cfg.render = render;
    if (!(max_time >= 0 && max_time <= scenarios::kMaxEpisodeTime))
      throw py::value_error("max_time must be between 0 (the scenario's) and 36000 s");
    cfg.max_time = max_time;
    cfg.planner = planner;
    agents::make_planner(planner);  // unknown names throw listing the known ones
    cfg.reward = to_reward(reward);
    core_ = std::make_unique<EnvCore>(sc, seed, cfg);
  }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    {
      py::gil_scoped_release release;
      core_->reset(seed);
    }
    return py::make_tuple(obs(), make_info(*core_, nullptr));
  }

  py::tuple step(py::handle action) {
    if (!core_->started()) throw std::logic_error("call reset() before step()");
    agents::Decision d = decision_from_action(action, core_->scenario());
    StepOut out;
    {
      py::gil_scoped_release release;
      out = core_->step(d);
    }
    return py::make_tuple(obs(), out.reward, out.terminated, out.truncated, make_info(*core_, &out));
  }

  py::dict obs() const {
    sim::Snapshot s = core_->episode().snapshot();
    return make_obs(s, core_->scenario(), core_->config().render ? &core_->frame() : nullptr);
  }

  // The top-down view (render/topdown.h) with the current plan and answer.
  py::array_t<std::uint8_t> render_topdown(int size, double extent) const {
    if (!core_->started()) throw std::logic_error("call reset() before render()");
    render::TopDownOverlay overlay;
    for (const auto& p : core_->episode().trajectory().points) overlay.plan.push_back(p.pose);
    const auto& decisions = core_->episode().log().decisions;
    if (!decisions.empty()) overlay.text = decisions.back().text;
    render::TopDownOptions o;
    o.size = size;
    o.extent = extent;
    Image img;
    {
      py::gil_scoped_release release;
      img = render::render_topdown(core_->episode().snapshot(), core_->scenario(), overlay, o);
    }
    return image_array(img);
  }

  // Depth (float32, m along the optical axis, +inf where nothing is hit) and instance ids
  // (uint16: 0 background, 1 + person id for people, render/scene_geometry.h) of the current
  // camera view, on request: the frame drawn again with both buffers, same camera and noise.
  py::dict camera_images() const {
    if (!core_->started()) throw std::logic_error("call reset() first");
    if (!core_->config().render) throw std::logic_error("camera_images() needs render=True");
    const sim::Snapshot snap = core_->episode().snapshot();
    render::EgoOptions o;
    o.depth = true;
    o.ids = true;
    o.noise_seed = cli::frame_noise_seed(core_->seed(), snap.t);
    render::EgoFrame f;
    {
      py::gil_scoped_release release;
      f = render::render_ego(snap, core_->scenario(), o);
    }
    const auto h = static_cast<py::ssize_t>(f.height()), w = static_cast<py::ssize_t>(f.width());
    py::array_t<float> depth({h, w});
    py::array_t<std::uint16_t> ids({h, w});
    std::memcpy(depth.mutable_data(), f.depth.data(), f.depth.size() * sizeof(float));
    std::memcpy(ids.mutable_data(), f.ids.data(), f.ids.size() * sizeof(std::uint16_t));
    py::dict out;
    out["image"] = image_array(f.rgb);
    out["depth"] = depth;
    out["ids"] = ids;
    return out;
  }

  EnvCore& core() { return *core_; }

 private:
  std::unique_ptr<EnvCore> core_;
};

// ---------------------------------------------------------------- VectorEnv

// n EnvCores stepped in one call on persistent worker threads (env i always on worker
// i % threads, so each worker's thread-local GL context keeps its maps). Finished envs reset
// themselves (same-step autoreset, Gymnasium 0.29's vector convention).
class PyVectorEnv {
 public:
  PyVectorEnv(py::list scenarios_in, int n, std::uint64_t seed, bool render, py::handle camera,
              double max_time, const std::string& planner, py::handle reward, int threads) {
    if (n < 1) throw py::value_error("n must be >= 1");
    if (scenarios_in.empty()) throw py::value_error("VectorEnv needs at least one scenario");
    std::vector<std::shared_ptr<const scenarios::Scenario>> scs;
    for (auto h : scenarios_in) {
      auto sc = to_scenario(h);
      auto copy = std::make_shared<scenarios::Scenario>(*sc);
      apply_camera(*copy, camera);
      scs.push_back(copy);
    }
    EnvConfig cfg;
    cfg.render = render;
    cfg.max_time = max_time;
    cfg.planner = planner;
    cfg.reward = to_reward(reward);
    // Env i runs scenario i % len(scenarios) with seed seed + i.
    for (int i = 0; i < n; ++i) {
      const auto& sc = scs[static_cast<size_t>(i) % scs.size()];
      if (render && (sc->robot.camera.image_width != scs[0]->robot.camera.image_width ||
                     sc->robot.camera.image_height != scs[0]->robot.camera.image_height))
        throw py::value_error("VectorEnv: every scenario's camera must have the same size");
      envs_.push_back(std::make_unique<EnvCore>(sc, seed + static_cast<std::uint64_t>(i), cfg));
    }
    render_ = render;
    width_ = scs[0]->robot.camera.image_width;
    height_ = scs[0]->robot.camera.image_height;
    int t = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
    t = std::max(1, std::min(t, n));
    for (int k = 0; k < t; ++k) workers_.emplace_back([this, k] { worker(k); });
    nthreads_ = t;
  }

  ~PyVectorEnv() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    py::gil_scoped_release release;
    for (auto& w : workers_) w.join();
  }

  int num_envs() const { return static_cast<int>(envs_.size()); }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    run_all([&](size_t i) {
      std::optional<std::uint64_t> s;
      if (seed) s = *seed + i;
      envs_[i]->reset(s);
    });
    return py::make_tuple(batched_obs(), py::dict());
  }

  py::tuple step(py::handle actions) {
    const size_t n = envs_.size();
    std::vector<agents::Decision> decisions(n);
    py::sequence seq;
    if (py::isinstance<py::str>(actions) || !py::isinstance<py::sequence>(actions)) {
      auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(actions);
      if (!arr) throw py::value_error("actions must be a sequence of n actions or an (n, 2) array");
      seq = py::cast<py::sequence>(py::list(arr.attr("tolist")()));
    } else {
      seq = actions.cast<py::sequence>();
    }
    if (seq.size() != n)
      throw py::value_error("expected " + std::to_string(n) + " actions, got " +
                            std::to_string(seq.size()));
    for (size_t i = 0; i < n; ++i) {
      if (!envs_[i]->started()) throw std::logic_error("call reset() before step()");
      decisions[i] = decision_from_action(seq[i], envs_[i]->scenario());
    }
    py::array_t<double> reward(static_cast<py::ssize_t>(n));
    py::array_t<bool> terminated(static_cast<py::ssize_t>(n)), truncated(static_cast<py::ssize_t>(n));
    std::vector<StepOut> outs(n);
    std::vector<std::string> outcomes(n);
    std::vector<eval::MetricValues> metrics(n);
    run_all([&](size_t i) {
      outs[i] = envs_[i]->step(decisions[i]);
      if (outs[i].terminated || outs[i].truncated) {
        const sim::EpisodeLog& log = envs_[i]->episode().log();
        outcomes[i] = sim::to_string(log.outcome);
        eval::EpisodeInfo ei = sim::episode_info(envs_[i]->scenario());
        if (envs_[i]->config().max_time > 0) ei.time_limit = envs_[i]->config().max_time;
        metrics[i] = eval::compute_metrics(log, ei);
        envs_[i]->reset(std::nullopt);
      }
    });
    py::list final_outcome, final_metrics;
    for (size_t i = 0; i < n; ++i) {
      reward.mutable_at(i) = outs[i].reward;
      terminated.mutable_at(i) = outs[i].terminated;
      truncated.mutable_at(i) = outs[i].truncated;
      final_outcome.append(outcomes[i].empty() ? py::object(py::none()) : py::str(outcomes[i]));
      final_metrics.append(outcomes[i].empty() ? py::object(py::none())
                                               : py::object(metrics_dict(metrics[i])));
    }
    py::dict info;
    info["final_outcome"] = final_outcome;
    info["final_metrics"] = final_metrics;
    return py::make_tuple(batched_obs(), reward, terminated, truncated, info);
  }

 private:
  py::dict batched_obs() {
    const auto n = static_cast<py::ssize_t>(envs_.size());
    py::dict obs;
    py::array_t<double> robot({n, static_cast<py::ssize_t>(kRobotFields)}), goal({n, py::ssize_t{2}}),
        t(n);
    py::array_t<std::uint8_t> image;
    if (render_) image = py::array_t<std::uint8_t>({n, static_cast<py::ssize_t>(height_),
                                                    static_cast<py::ssize_t>(width_), py::ssize_t{3}});
    py::list people;
    for (py::ssize_t i = 0; i < n; ++i) {
      const EnvCore& e = *envs_[static_cast<size_t>(i)];
      sim::Snapshot s = e.episode().snapshot();
      fill_robot(s, robot.mutable_data(i, 0));
      fill_goal(s, e.scenario(), goal.mutable_data(i, 0));
      t.mutable_at(i) = s.t;
      if (render_) {
        const Image& f = e.frame();
        std::memcpy(image.mutable_data(i, 0, 0, 0), f.rgb.data(), f.rgb.size());
      }
      people.append(people_array(s));
    }
    if (render_) obs["image"] = image;
    obs["robot"] = robot;
    obs["goal"] = goal;
    obs["t"] = t;
    obs["privileged"] = py::dict(py::arg("people") = people);
    return obs;
  }

  // Runs f(i) for every env on its worker, GIL released; rethrows the first error.
  void run_all(const std::function<void(size_t)>& f) {
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mu_);
      task_ = &f;
      error_ = nullptr;
      pending_ = nthreads_;
      ++generation_;
      cv_.notify_all();
      done_cv_.wait(lock, [&] { return pending_ == 0; });
      task_ = nullptr;
    }
    if (error_) std::rethrow_exception(error_);
  }

  void worker(int k) {
    long seen = 0;
    for (;;) {
      const std::function<void(size_t)>* task;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return quit_ || generation_ != seen; });
        if (quit_) return;
        seen = generation_;
        task = task_;
      }
      std::exception_ptr err;
      for (size_t i = static_cast<size_t>(k); i < envs_.size(); i += static_cast<size_t>(nthreads_)) {
        try {
          (*task)(i);
        } catch (...) {
          if (!err) err = std::current_exception();
        }
      }
      std::lock_guard<std::mutex> lock(mu_);
      if (err && !error_) error_ = err;
      if (--pending_ == 0) done_cv_.notify_all();
    }
  }

  std::vector<std::unique_ptr<EnvCore>> envs_;
  bool render_ = true;
  int width_ = 0, height_ = 0;
  int nthreads_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  const std::function<void(size_t)>* task_ = nullptr;
  long generation_ = 0;
  int pending_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

// ---------------------------------------------------------------- Python policies in sweeps

// fn(obs) -> action as a registered policy; called from sweep worker threads under the GIL.
// The function object is borrowed: sweep() keeps its dict alive for the sweep's duration.
class PythonPolicy : public agents::Policy {
 public:
  PythonPolicy(std::string name, PyObject* fn, bool image)
      : name_(std::move(name)), fn_(fn), image_(image) {}
  std::string name() const override { return name_; }
  bool needs_image() const override { return image_; }
  agents::Decision decide(const agents::Observation& o) override {
    py::gil_scoped_acquire gil;
    try {
      const bool sensed = o.privileged && !o.scenario.robot.perception.privileged;
      py::dict obs = make_obs(sensed ? *o.privileged : o.snapshot, o.scenario, o.image,
                              sensed ? &o.snapshot : nullptr);
      py::object action = py::handle(fn_)(obs);
      return decision_from_action(action, o.scenario);
    } catch (py::error_already_set& e) {
      throw std::runtime_error("python policy '" + name_ + "': " + e.what());
    }
  }

 private:
  std::string name_;
  PyObject* fn_;
  bool image_;
};

struct Registration {
  std::vector<std::string> names;
  ~Registration() {
    for (const auto& n : names) agents::unregister_policy(n);
  }
};

// The suite with `policies` (Python names) added after (or, baselines=false, instead of) its own,
// keeping its order: scenario file, variation, policy, seed.
scenarios::Suite with_policies(const scenarios::Suite& suite, const std::vector<std::string>& names,
                               bool baselines, std::optional<int> seeds) {
  scenarios::Suite out = suite;
  out.episodes.clear();
  size_t i = 0;
  while (i < suite.episodes.size()) {
    size_t j = i;
    std::vector<std::string> policies;
    std::vector<std::uint64_t> seed_list;
    while (j < suite.episodes.size() &&
           suite.episodes[j].scenario_file == suite.episodes[i].scenario_file &&
           suite.episodes[j].variation == suite.episodes[i].variation) {
      const auto& e = suite.episodes[j];
      if (std::find(policies.begin(), policies.end(), e.policy) == policies.end())
        policies.push_back(e.policy);
      if (std::find(seed_list.begin(), seed_list.end(), e.seed) == seed_list.end())
        seed_list.push_back(e.seed);
      ++j;
    }
    if (seeds) {
      seed_list.clear();
      for (int s = 0; s < *seeds; ++s) seed_list.push_back(static_cast<std::uint64_t>(s));
    }
    if (!baselines) policies.clear();
    for (const auto& n : names) policies.push_back(n);
    for (const auto& p : policies)
      for (auto s : seed_list) {
        scenarios::EpisodeSpec e = suite.episodes[i];
        e.policy = p;
        e.seed = s;
        out.episodes.push_back(e);
      }
    i = j;
  }
  return out;
}

py::dict py_sweep(const std::string& suite_path, py::dict policies, int jobs, const std::string& out,
                  bool baselines, std::optional<int> seeds, bool render, bool resume,
                  double max_time, const std::string& metrics_profile, const std::string& planner) {
  scenarios::Suite suite = scenarios::load_suite(suite_path);
  Registration reg;
  std::vector<std::string> names;
  for (auto [k, v] : policies) {
    const std::string name = py::str(k);
    if (!PyCallable_Check(v.ptr())) throw py::value_error("policy '" + name + "' is not callable");
    PyObject* fn = v.ptr();
    agents::register_policy(name, [name, fn, render](const scenarios::PolicySpec&,
                                                     const scenarios::Scenario&,
                                                     const agents::PolicyOptions&) {
      return std::make_unique<PythonPolicy>(name, fn, render);
    });
    reg.names.push_back(name);
    names.push_back(name);
  }
  if (seeds && *seeds < 1) throw py::value_error("seeds must be >= 1");
  if (!names.empty() || seeds) suite = with_policies(suite, names, baselines, seeds);
  const std::string dup = scenarios::first_duplicate_key(suite);
  if (!dup.empty()) throw py::value_error(dup);

  sim::SweepOptions o;
  o.jobs = jobs;
  o.out_dir = out;
  o.resume = resume;
  o.max_time = max_time;
  o.metrics_profile = metrics_profile;
  o.planner = planner;
  o.make_renderer = [](std::uint64_t seed) { return cli::default_frame_renderer(seed); };
  sim::SweepSummary s;
  {
    py::gil_scoped_release release;
    sim::prepare_output_folder(out);
    s = sim::run_sweep(suite, o);
  }
  py::dict d;
  d["suite_episodes"] = s.suite_episodes;
  d["ran"] = s.ran;
  d["failed"] = s.failed;
  d["already_stored"] = s.already_stored;
  d["wall_s"] = s.wall_s;
  d["db_path"] = s.db_path;
  d["csv_path"] = s.csv_path;
  return d;
}

// ---------------------------------------------------------------- results

// Column-wise dicts: episodes (one row per episode) and metrics (wide: one column per metric).
py::dict py_results(const std::string& dir) {
  eval::ResultSet rs;
  {
    py::gil_scoped_release release;
    rs = sim::read_results(dir);
  }
  py::dict episodes, metrics;
  std::vector<long> index, steps, plan_timeouts;
  std::vector<std::string> key, hash, scenario, scenario_file, variation, policy, status, outcome,
      error;
  std::vector<std::uint64_t> seed;
  std::vector<double> sim_time, wall_ms;
  const auto names = rs.metric_names();
  std::map<std::string, std::vector<double>> cols;
  for (const auto& n : names) cols[n];
  for (const auto& e : rs.episodes) {
    index.push_back(e.index);
    key.push_back(e.key);
    hash.push_back(e.config_hash);
    scenario.push_back(e.scenario);
    scenario_file.push_back(e.scenario_file);
    variation.push_back(e.variation);
    seed.push_back(e.seed);
    policy.push_back(e.policy);
    status.push_back(e.status);
    outcome.push_back(e.outcome);
    error.push_back(e.error);
    steps.push_back(e.steps);
    sim_time.push_back(e.sim_time);
    wall_ms.push_back(e.wall_ms);
    plan_timeouts.push_back(e.plan_timeouts);
    for (const auto& n : names) cols[n].push_back(eval::metric(e.metrics, n));
  }
  episodes["index"] = index;
  episodes["key"] = key;
  episodes["scenario"] = scenario;
  episodes["scenario_file"] = scenario_file;
  episodes["variation"] = variation;
  episodes["seed"] = seed;
  episodes["policy"] = policy;
  episodes["status"] = status;
  episodes["outcome"] = outcome;
  episodes["error"] = error;
  episodes["steps"] = steps;
  episodes["sim_time"] = sim_time;
  episodes["wall_ms"] = wall_ms;
  episodes["plan_timeouts"] = plan_timeouts;
  episodes["config_hash"] = hash;
  metrics["index"] = index;
  metrics["scenario"] = scenario;
  metrics["variation"] = variation;
  metrics["seed"] = seed;
  metrics["policy"] = policy;
  for (const auto& n : names) metrics[py::str(n)] = cols[n];
  py::dict out;
  out["episodes"] = episodes;
  out["metrics"] = metrics;
  out["metric_names"] = names;
  out["meta"] = rs.meta;
  out["source"] = rs.source;
  return out;
}

// ---------------------------------------------------------------- model

class PyModel {
 public:
  explicit PyModel(const std::string& dir, int threads) {
    model::EsocialnavLoadOptions o;
    o.threads = threads;
    const std::string d = dir.empty() ? model::default_model_dir() : dir;
    py::gil_scoped_release release;
    model_ = model::EsocialnavModel::load(d, o);
  }
  // One question (str) -> its answer; a list of questions -> every answer of the dialog.
  py::object ask(py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> image,
                 py::object questions, int max_tokens) {
    Image img = image_from_array(image);
    model::GenerationOptions g;
    if (max_tokens > 0) g.max_new_tokens = max_tokens;
    if (py::isinstance<py::str>(questions)) {
      const std::vector<std::string> q{questions.cast<std::string>()};
      std::string a;
      {
        py::gil_scoped_release release;
        a = model_->ask(img, q, g);
      }
      return py::str(a);
    }
    const auto q = questions.cast<std::vector<std::string>>();
    if (q.empty()) throw py::value_error("ask needs at least one question");
    std::vector<std::string> answers;
    {
      py::gil_scoped_release release;
      answers = model_->ask_dialog(img, q, g);
    }
    return py::cast(answers);
  }
  std::string describe() const { return model_->describe(); }
  std::string dir() const { return model_->dir(); }

 private:
  std::unique_ptr<model::EsocialnavModel> model_;
};

}  // namespace

PYBIND11_MODULE(_socnav, m) {
  m.doc() = "socnav: closed-loop social-navigation simulator (C++ core; docs/python.md)";
  m.attr("__version__") = sim::socnav_version();

  // C++ exceptions at the boundary: bad input (InputError, invalid_argument) -> ValueError,
  // misuse (logic_error) -> RuntimeError; pybind11 maps the rest.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::logic_error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<scenarios::Scenario>(m, "Scenario")
      .def_readonly("name", &scenarios::Scenario::name)
      .def_readonly("description", &scenarios::Scenario::description)
      .def_readonly("source_file", &scenarios::Scenario::source_file)
      .def_readonly("time_limit", &scenarios::Scenario::time_limit)
      .def_readonly("physics_dt", &scenarios::Scenario::physics_dt)
      .def_readonly("decision_period", &scenarios::Scenario::decision_period)
      .def_readonly("stop_on_collision", &scenarios::Scenario::stop_on_collision)
      .def_property_readonly("policy", [](const scenarios::Scenario& s) { return s.policy.name; })
      .def_property_readonly("start", [](const scenarios::Scenario& s) {
        return py::make_tuple(s.robot.start.x, s.robot.start.y, s.robot.start.theta);
      })
      .def_property_readonly("goal", [](const scenarios::Scenario& s) {
        return py::make_tuple(s.robot.goal.x(), s.robot.goal.y());
      })
      .def_property_readonly("camera", [](const scenarios::Scenario& s) {
        const auto& c = s.robot.camera;
        return py::dict(py::arg("width") = c.image_width, py::arg("height") = c.image_height,
                        py::arg("hfov") = c.hfov, py::arg("pitch") = c.pitch,
                        py::arg("mount_height") = c.mount_height, py::arg("noise") = c.noise);
      })
      .def("to_yaml", [](const scenarios::Scenario& s) {
        return scenarios::to_yaml(scenarios::scenario_to_value(s));
      }, "The scenario with every default written out (`socnav scenarios show`).")
      .def("__repr__", [](const scenarios::Scenario& s) {
        return "<socnav.Scenario '" + s.name + "' from " + s.source_file + ">";
      });

  m.def("load_scenario", [](const std::string& path) {
    py::gil_scoped_release release;
    return scenarios::load_scenario(path);
  }, py::arg("path"), "Loads and validates a scenario YAML file (ValueError on bad input).");
  m.def("scenarios", [](const std::string& dir) {
    std::vector<scenarios::Scenario> out;
    py::gil_scoped_release release;
    for (const auto& f : scenarios::find_yaml_files(dir))
      if (!scenarios::is_suite_file(f)) out.push_back(scenarios::load_scenario(f));
    return out;
  }, py::arg("dir"), "Every scenario (not suite) file under DIR, loaded, in sorted path order.");
  m.def("policy_names", &agents::policy_names, "The registered policy names.");
  m.def("parse_action", [](const std::string& text) {
    agents::ParseResult p = agents::parse_action(text);
    py::dict d;
    d["ok"] = p.ok;
    d["status"] = p.status;
    if (p.ok) {
      d["maneuver"] = agents::to_string(p.action.maneuver);
      d["speed"] = agents::to_string(p.action.speed);
      d["target"] = p.action.target;
      d["sentence"] = agents::format_action(p.action);
      d["confidence"] = p.confidence;
    }
    return d;
  }, py::arg("text"), "The action language parser (docs/actions.md).");

  py::class_<PyEnv>(m, "_Env")
      .def(py::init<py::handle, std::uint64_t, bool, py::handle, double, const std::string&,
                    py::handle>(),
           py::arg("scenario"), py::arg("seed") = 0, py::arg("render") = true,
           py::arg("camera") = py::none(), py::arg("max_time") = 0.0,
           py::arg("planner") = agents::kDefaultPlanner, py::arg("reward") = py::none())
      .def("reset", &PyEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyEnv::step, py::arg("action"))
      .def("render_topdown", &PyEnv::render_topdown, py::arg("size") = 384, py::arg("extent") = 16.0)
      .def("camera_images", &PyEnv::camera_images,
           "Depth (m) and instance ids of the current camera view, beside its image.")
      .def("spaces", [](PyEnv& e) {
        return space_description(e.core().scenario(), e.core().config().render);
      })
      .def_property_readonly("scenario", [](PyEnv& e) { return e.core().scenario(); })
      .def("trajectory_csv", [](PyEnv& e) {
        if (!e.core().started()) throw std::logic_error("call reset() first");
        return sim::trajectory_csv(e.core().episode().log());
      }, "The episode so far as `socnav run`'s trajectory.csv.");

  py::class_<PyVectorEnv>(m, "_VectorEnv")
      .def(py::init<py::list, int, std::uint64_t, bool, py::handle, double, const std::string&,
                    py::handle, int>(),
           py::arg("scenarios"), py::arg("n"), py::arg("seed") = 0, py::arg("render") = true,
           py::arg("camera") = py::none(), py::arg("max_time") = 0.0,
           py::arg("planner") = agents::kDefaultPlanner, py::arg("reward") = py::none(),
           py::arg("threads") = 0)
      .def_property_readonly("num_envs", &PyVectorEnv::num_envs)
      .def("reset", &PyVectorEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyVectorEnv::step, py::arg("actions"));

  m.def("_sweep", &py_sweep, py::arg("suite"), py::arg("policies"), py::arg("jobs"),
        py::arg("out"), py::arg("baselines"), py::arg("seeds"), py::arg("render"),
        py::arg("resume"), py::arg("max_time"), py::arg("metrics_profile"), py::arg("planner"));
  m.def("_results", &py_results, py::arg("dir"));

  py::class_<PyModel>(m, "Model")
      .def(py::init<const std::string&, int>(), py::arg("dir") = "", py::arg("threads") = 1,
           "Loads an E-SocialNav checkpoint folder (default: the embedded model).")
      .def("ask", &PyModel::ask, py::arg("image"), py::arg("questions"), py::arg("max_tokens") = 0,
           "Answers a question (str) or every turn of a dialog (list of str) about an HxWx3 "
           "uint8 image.")
      .def("describe", &PyModel::describe)
      .def_property_readonly("dir", &PyModel::dir);
}
