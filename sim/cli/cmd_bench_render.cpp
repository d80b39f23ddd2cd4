// socnav bench render --people N: egocentric frames per second on a sidewalk scene with N
// walking people spread over the camera's view, as JSON (median of several timed runs).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include "render/ego_renderer.h"
#include "render/image_io.h"
#include "scenarios/scenario.h"
#include "sim/cli/bench.h"
#include "sim/cli/option_ranges.h"
#include "common/rng.h"

namespace socnav::cli {
namespace {

struct BenchArgs {
  int people = 50;
  int frames = 200;  // per run
  int runs = 5;
  int width = 384, height = 384;
  bool depth = false, ids = false, noise = false;
  std::string out;  // optional PNG of the first frame
};

// A street: sidewalk, road with a crosswalk, a grass strip, a building wall with a door.
const char* kSceneYaml = R"(
format: socnav/scenario@1
name: bench_render_street
map:
  surface: sidewalk
  walls:
    - points: [[-10, 6], [60, 6]]
      height: 8
      thickness: 0.3
  doors:
    - {from: [12, 5.85], to: [13.4, 5.85]}
  regions:
    - {surface: road, polygon: [[-10, -16], [60, -16], [60, -6], [-10, -6]]}
    - {surface: grass, polygon: [[-10, -6], [60, -6], [60, -4.5], [-10, -4.5]]}
    - {surface: crosswalk, polygon: [[20, -16], [23, -16], [23, -6], [20, -6]]}
robot:
  start: [0, 0, 0]
  goal: [50, 0]
time_limit: 120
policy:
  name: stop
)";

sim::Snapshot make_crowd(int n, std::uint64_t seed) {
  sim::Snapshot s;
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    sim::PersonState p;
    p.id = i;
    // Spread over a 100-degree wedge ahead, 2 to 30 m away: most are in the 90-degree view.
    double range = rng.uniform(2.0, 30.0), bearing = rng.uniform(-0.87, 0.87);
    p.position = {range * std::cos(bearing), std::clamp(range * std::sin(bearing), -4.0, 5.5)};
    p.heading = rng.uniform(-M_PI, M_PI);
    p.velocity = 1.2 * sim::Vec2(std::cos(p.heading), std::sin(p.heading));
    p.gait_phase = rng.uniform(0, 2 * M_PI);
    s.people.push_back(p);
    sim::PersonAttributes a;
    a.height = rng.uniform(1.5, 1.9);
    a.radius = rng.uniform(0.22, 0.3);
    a.shirt = {static_cast<std::uint8_t>(rng.below(256)), static_cast<std::uint8_t>(rng.below(256)),
               static_cast<std::uint8_t>(rng.below(256))};
    a.trousers = {static_cast<std::uint8_t>(rng.below(120)), static_cast<std::uint8_t>(rng.below(120)),
                  static_cast<std::uint8_t>(rng.below(160))};
    a.hat = rng.bernoulli(0.3);
    a.bag = rng.bernoulli(0.3);
    s.attributes.push_back(a);
  }
  return s;
}

// CPU time of the whole process (all threads, llvmpipe's included), s: unlike wall time, it
// hardly depends on how loaded the machine is.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Moves everyone one 20 Hz step so no two frames are the same.
void advance(sim::Snapshot& s, double dt) {
  s.t += dt;
  for (auto& p : s.people) {
    p.position += dt * p.velocity;
    p.gait_phase = std::fmod(p.gait_phase + dt * p.velocity.norm() / 0.7 * M_PI, 2 * M_PI);
  }
}

int run(const BenchArgs& a) {
  if (a.people < 0 || a.people > render::kMaxPersonId) throw UsageError("--people out of range");
  if (a.frames < 1 || a.runs < 1) throw UsageError("--frames and --runs must be >= 1");
  scenarios::Scenario scenario = scenarios::load_scenario_text(kSceneYaml, "<bench render>");
  scenarios::CameraSpec camera = scenario.robot.camera;
  camera.image_width = a.width;
  camera.image_height = a.height;
  camera.noise = a.noise;
  render::EgoOptions options;
  options.camera = &camera;
  options.depth = a.depth;
  options.ids = a.ids;

  // Context creation and the first frame (shaders compile on first use) are timed apart.
  const auto setup_start = std::chrono::steady_clock::now();
  render::EgoRenderer renderer;
  sim::Snapshot snap = make_crowd(a.people, 7);
  render::EgoOptions count_options = options;
  count_options.ids = true;
  render::EgoFrame first = renderer.render(snap, scenario, count_options);  // warm-up, visibility
  const double first_frame_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - setup_start).count();
  if (!a.out.empty()) render::write_png(a.out, first.rgb);
  std::vector<bool> seen(a.people, false);
  for (auto id : first.ids)
    if (render::person_of(id) >= 0) seen[render::person_of(id)] = true;
  int visible = static_cast<int>(std::count(seen.begin(), seen.end(), true));

  std::vector<double> fps, cpu_ms;
  std::uint64_t checksum = 0;
  for (int r = 0; r < a.runs; ++r) {
    sim::Snapshot s = snap;
    const double cpu_start = process_cpu_seconds();
    auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < a.frames; ++f) {
      options.noise_seed = static_cast<std::uint64_t>(f);
      render::EgoFrame frame = renderer.render(s, scenario, options);
      checksum += frame.rgb.rgb[frame.rgb.rgb.size() / 2];  // keep the work observable
      advance(s, 0.05);
    }
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fps.push_back(a.frames / seconds);
    cpu_ms.push_back(1000.0 * (process_cpu_seconds() - cpu_start) / a.frames);
  }
  auto median_of = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double median = median_of(fps);
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 1) load[0] = -1;
  const char* lp_threads = std::getenv("LP_NUM_THREADS");
  nlohmann::json j = {{"bench", "render"},
                      {"people", a.people},
                      {"visible_people", visible},
                      {"width", a.width},
                      {"height", a.height},
                      {"depth", a.depth},
                      {"ids", a.ids},
                      {"noise", a.noise},
                      {"frames_per_run", a.frames},
                      {"runs", a.runs},
                      {"fps", fps},
                      {"fps_median", median},
                      {"ms_per_frame_median", 1000.0 / median},
                      {"cpu_ms_per_frame", cpu_ms},
                      {"cpu_ms_per_frame_median", median_of(cpu_ms)},
                      {"load_average_1min", load[0]},
                      {"first_frame_ms", first_frame_ms},
                      {"lp_num_threads", lp_threads ? lp_threads : "default"},
                      {"gl", renderer.description()},
                      {"checksum", checksum}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

BenchRegistrar reg("render", [](CLI::App& bench) -> std::function<int()> {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = bench.add_subcommand("render", "Egocentric frames per second (OSMesa)");
  cmd->add_option("--people", args->people, "People in the scene")
      ->transform(IntRange(0, 10000))
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Frames per timed run")
      ->transform(IntRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--runs", args->runs, "Timed runs (the median is reported)")
      ->transform(IntRange(1, 1000))
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Image width, px")
      ->transform(IntRange(8, 4096))
      ->capture_default_str();
  cmd->add_option("--height", args->height, "Image height, px")
      ->transform(IntRange(8, 4096))
      ->capture_default_str();
  cmd->add_flag("--depth", args->depth, "Also read back the depth image");
  cmd->add_flag("--ids", args->ids, "Also draw and read back the instance id image");
  cmd->add_flag("--noise", args->noise, "Camera noise and exposure jitter on");
  cmd->add_option("--out", args->out, "Write the first frame to this PNG");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
