#pragma once
// Episode metrics, computed from the EpisodeLog alone. Each metric states its definition and
// source in docs/metrics.md. A metric that is undefined for an episode (time to goal of a failed
// run, distance to people with no people) is NaN, written as null — never a silent zero.
//
// The catalogue is a registry of Metric objects, one number each, keyed by an id ("spl",
// "hunav.avg_acceleration", ...). A MetricProfile picks metrics from the catalogue, names its
// outputs and sets the thresholds, so `--metrics-profile hunav` reproduces HuNavSim's names and
// definitions while the default `socnav` profile is the whole catalogue under socnav's own.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/core/episode_log.h"
#include "sim/core/map.h"

namespace socnav::eval {

// What metrics need besides the log: the task and the robot's size.
struct EpisodeInfo {
  sim::Vec2 start{0, 0};
  double start_heading = 0;  // rad
  sim::Vec2 goal{0, 0};
  double goal_radius = 0.3;  // m
  double robot_radius = 0.3; // m
  double max_speed = 1.0;    // m/s, for STL's reference time l*/v_max
  double time_limit = 60;    // s
  const sim::StaticMap* map = nullptr;
  // l* (m): shortest collision-free start->goal length for the robot's disc. NaN: compute it
  // from `map` (sim/core/shortest_path.h); +inf: unreachable. Sweeps compute it once per
  // scenario and pass it in, since every seed and policy shares it.
  double reference_path_length = std::numeric_limits<double>::quiet_NaN();
  std::vector<sim::Vec2> reference_path;  // its waypoints (m), when known
};

// Ordered (name, value) pairs; order is the catalogue order, stable across versions.
using MetricValues = std::vector<std::pair<std::string, double>>;

// Which way is better; regress and compare read it.
enum class Better { kHigher, kLower, kNone };
const char* to_string(Better better);

// Thresholds and switches of the definitions. Defaults are the socnav profile; other profiles
// override some (see profiles.cpp and docs/metrics.md).
struct MetricParams {
  double goal_radius = -1;          // m; < 0: the scenario's goal radius; 0: the robot radius
  double collision_distance = -std::numeric_limits<double>::infinity();  // m: d_s below it is
                                    // a collision besides the simulator's contact events
  double collision_cooldown = 0;    // s: contacts closer in time than this count once
  bool cooldown_per_person = false; // each person (and the walls) has its own cool-down window
                                    // (SocNavBench); false: one window for all contacts
  bool recount_contact = false;     // every step in contact (event or d_s < collision_distance)
                                    // is a new collision once the person's window has passed,
                                    // at most one person per step (SocNavBench's robot check)
  bool person_collision_ends_episode = true;  // false: a person collision does not stop a
                                    // later arrival from counting as success (SocNavBench
                                    // keep_episode_running); wall collisions always do
  bool end_at_termination = false;  // the robot's record ends at the first step within
                                    // goal_radius (within the time limit) or with a wall
                                    // contact: SocNavBench's robot stops acting there, while
                                    // socnav's episode may go on to a smaller scenario radius
  double stall_speed = 0.05;        // m/s (robot_sf)
  double stall_angular_speed = std::numeric_limits<double>::infinity();  // rad/s
  double progress_window = 5;       // s (robot_sf failure to progress)
  double progress_min = 0.1;        // m of progress toward the goal per window
  double danger_distance = 0.2;     // m of d_s (CrowdNav discomfort distance)
  double near_miss_min = 0, near_miss_max = 0.25;  // m of d_s (robot_sf's band, as surface)
  double intimate = 0.45, personal = 1.2, social = 3.6;  // m, Hall's zones
  double group_ahead = 1.5;         // m, o-space centre ahead of each member (HuNavSim)
  double psc_distance = 0.45;       // m of d_s: compliant when every person is beyond it
  double psc_centre_distance = 0.5; // m of d_c (iGibson)
  double personal_radius = 1.2;     // m of d_s, time in personal space (SEAN)
  double yield_radius = 1.5;        // m of d_c (Habitat 3.0)
  double yield_speed = 0.1;         // m/s: "nearly stops"
  double gaze_half_angle = 5.0 * M_PI / 180;   // rad (Arena "being looked at")
  double fov_half_angle = 60.0 * M_PI / 180;   // rad (120 degree field of view)
  double surprise_distance = 1.2;   // m of d_s: appearing in view closer than this surprises
  double panic_sigma = 0.45;        // m, width of the panic cost's miss-distance falloff
  double still_window = 1.0;        // s, SEAN time not moving window
  double still_distance = 0.01;     // m moved per window below which the robot counts as still
};

class MetricContext;  // eval/metric_context.h: the log with per-step quantities precomputed

// One number computed from an episode. Metrics are registered by id in the catalogue.
class Metric {
 public:
  virtual ~Metric() = default;
  virtual const std::string& id() const = 0;
  virtual const std::string& unit() const = 0;
  virtual Better better() const = 0;
  virtual const std::string& family() const = 0;   // outcome, motion, safety, proxemics, impact
  virtual const std::string& summary() const = 0;  // one line; docs/metrics.md has the rest
  virtual double compute(const MetricContext& context) const = 0;
};

// Every metric, in catalogue order.
const std::vector<std::unique_ptr<Metric>>& metric_catalogue();
// The metric with this id; throws std::invalid_argument listing the known ids.
const Metric& find_metric(const std::string& id);

struct ProfileOutput {
  std::string name;       // the output's name in this profile (the tool's own name)
  std::string metric_id;  // catalogue id
};

struct MetricProfile {
  std::string name;
  std::string description;
  MetricParams params;
  std::vector<ProfileOutput> outputs;
};

inline constexpr const char* kDefaultProfile = "socnav";
// socnav (default), hunav, hunav-behaviours, socnavbench, crowdnav, sean, francis. Unknown names
// throw std::invalid_argument listing the known ones.
const MetricProfile& metric_profile(const std::string& name);
std::vector<std::string> metric_profile_names();

// Every output of a profile, in order, with what regress and compare need to know about it.
struct OutputInfo {
  std::string name;
  std::string unit;
  Better better = Better::kNone;
  bool is_rate = false;  // a 0/1 outcome per episode: aggregated with Wilson intervals
};
std::vector<OutputInfo> profile_outputs(const std::string& profile);

// All outputs of a profile for one episode.
MetricValues compute_metrics(const sim::EpisodeLog& log, const EpisodeInfo& info,
                             const std::string& profile = kDefaultProfile);

// The foundation's first metrics (a subset of the socnav profile, same names and values).
MetricValues compute_basic_metrics(const sim::EpisodeLog& log, const EpisodeInfo& info);

// Value of a metric by name; NaN when absent.
double metric(const MetricValues& values, const std::string& name);

}  // namespace socnav::eval
