// Recorded crowds that react (docs/replay.md): a replayed person keeps its recording exactly until
// the robot comes close (switch_distance) or a collision is near (switch_ttc), then avoids the
// robot under the crowd model; a `type: replay` spawn turns a whole file into a crowd; the drift
// metrics measure how far the crowd left the recording. Track files are generated here in the
// ETH/UCY layout (tab-separated frame, id, x, y; frames 10 apart at 0.4 s: frame_period 0.04).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "agents/crowd/crowd.h"
#include "crowd_test_util.h"
#include "eval/metrics.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;
using crowd_test::dist;
using crowd_test::scenario_yaml;
using sim::Vec2;

constexpr double kFramePeriod = 0.04;  // s per frame unit: 25 fps video, annotated every 10

struct Track {
  long long id;
  int first_frame, last_frame;     // multiples of 10
  std::function<Vec2(double)> at;  // position at time t (s) since frame 0
};

// Rows sorted by frame, ids interleaved, as the ETH/UCY files are.
std::string eth_ucy_text(const std::vector<Track>& tracks) {
  std::map<int, std::string> rows;
  for (const auto& tr : tracks) {
    for (int f = tr.first_frame; f <= tr.last_frame; f += 10) {
      Vec2 p = tr.at(f * kFramePeriod);
      char line[128];
      std::snprintf(line, sizeof line, "%d.0\t%lld.0\t%.3f\t%.3f\n", f, tr.id, p.x(), p.y());
      rows[f] += line;
    }
  }
  std::string text;
  for (const auto& [f, r] : rows) text += r;
  return text;
}

// A fresh folder per test holding the track file; scenarios there resolve `file:` against it.
struct Folder {
  fs::path dir;
  explicit Folder(const std::string& name) {
    dir = fs::temp_directory_path() / ("socnav_replay_" + std::to_string(getpid()) + "_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Folder() { fs::remove_all(dir); }
  std::string write(const std::string& file, const std::string& text) const {
    std::ofstream(dir / file) << text;
    return (dir / file).string();
  }
  scenarios::Scenario scenario(const std::string& yaml) const {
    return scenarios::load_scenario_text(yaml, (dir / "s.yaml").string());
  }
  sim::EpisodeResult run(const std::string& yaml, const std::string& policy = "stop") const {
    sim::RunOptions options;
    options.policy = policy;
    options.seed = 1;
    return sim::run_episode(scenario(yaml), options);
  }
};

// Person 1 walks along y = 0 from x = -6 at 1 m/s for 12 s (frames 0..300).
Track walker() {
  return {1, 0, 300, [](double t) { return Vec2(-6.0 + t, 0.0); }};
}

std::string one_person(const std::string& extra) {
  return "  model: orca\n  people:\n    - {behaviour: {type: replay, file: tracks.txt, id: 1, "
         "frame_period: 0.04" +
         extra + "}}\n";
}

double metric(const sim::EpisodeLog& log, const std::string& name) {
  eval::EpisodeInfo info;
  for (const auto& [n, x] : eval::compute_metrics(log, info, eval::kDefaultProfile))
    if (n == name) return x;
  ADD_FAILURE() << "no metric " << name;
  return 0;
}

// The recorded position of `person` at step `s`, when the log has one.
const sim::RecordedPosition* recorded(const sim::StepRecord& s, int person) {
  for (const auto& r : s.recorded)
    if (r.person == person) return &r;
  return nullptr;
}

// First step at which `person` is no longer replaying; -1 when it never switches.
int switch_step(const sim::EpisodeLog& log, int person) {
  for (size_t i = 0; i < log.steps.size(); ++i) {
    const auto* r = recorded(log.steps[i], person);
    if (r && !r->replaying) return static_cast<int>(i);
  }
  return -1;
}

TEST(ReplayReact, KeepsTheRecordingExactlyUntilTheRobotComesCloseThenAvoidsIt) {
  Folder f("avoid");
  f.write("tracks.txt", eth_ucy_text({walker()}));
  // The robot stands on the recorded path at x = 2: the recording walks right through it.
  auto r = f.run(scenario_yaml(one_person(", switch_distance: 2.0"), "[2, 0, 3.14]", "[1, 0]", 20));
  const auto& log = r.log;
  const int k = switch_step(log, 0);
  ASSERT_GT(k, 0) << "the person never switched";
  size_t replayed = 0;
  double closest = 1e9, closest_recorded = 1e9, departed = 0;
  for (int i = 0; i < static_cast<int>(log.steps.size()); ++i) {
    const auto& s = log.steps[i];
    const auto* rec = recorded(s, 0);
    if (i < k) {
      ASSERT_NE(rec, nullptr) << "t=" << s.t;
      EXPECT_TRUE(rec->replaying);
      EXPECT_EQ(s.people[0].position.x(), rec->position.x()) << "t=" << s.t;
      EXPECT_EQ(s.people[0].position.y(), rec->position.y()) << "t=" << s.t;
      EXPECT_NEAR(s.people[0].position.x(), -6.0 + s.t, 1e-9) << "t=" << s.t;
      ++replayed;
    } else if (rec) {
      EXPECT_FALSE(rec->replaying) << "a switch is for good, t=" << s.t;
      departed = std::max(departed, dist(s.people[0].position, rec->position));
    }
    if (rec) closest_recorded = std::min(closest_recorded, dist(rec->position, {2, 0}));
    if (s.people[0].active) closest = std::min(closest, dist(s.people[0].position, {2, 0}));
  }
  EXPECT_GT(replayed, 60u);  // walked 3 s on the recording first
  const double gap_at_switch = dist(log.steps[k - 1].people[0].position, {2, 0});
  EXPECT_LT(gap_at_switch, 2.0 + 0.06) << "switched within switch_distance";
  EXPECT_GT(gap_at_switch, 2.0 - 0.06);
  EXPECT_GT(departed, 0.3) << "its path leaves the recording";
  EXPECT_LT(closest_recorded, 0.03) << "the recording would have walked into the robot";
  EXPECT_GT(closest, 0.55) << "the person kept clear of the robot (radii 0.25 + 0.3)";
  EXPECT_GT(metric(log, "replay_drift_mean"), 0.0);
  EXPECT_GT(metric(log, "replay_drift_max"), 0.3);
  EXPECT_EQ(metric(log, "replay_switched"), 1.0);
  EXPECT_FALSE(log.steps.back().people[0].active)
      << "after the recording ends, the switched person leaves at the track's exit";
}

TEST(ReplayReact, DriftIsExactlyZeroWhenTheRobotIsNeverNear) {
  Folder f("zero");
  f.write("tracks.txt", eth_ucy_text({walker()}));
  auto r = f.run(scenario_yaml(one_person(", switch_distance: 2.0, switch_ttc: 3.0"),
                               "[-15, -15, 0]", "[-14, -15]", 14));
  EXPECT_EQ(switch_step(r.log, 0), -1);
  EXPECT_EQ(metric(r.log, "replay_drift_mean"), 0.0);
  EXPECT_EQ(metric(r.log, "replay_drift_max"), 0.0);
  EXPECT_EQ(metric(r.log, "replay_switched"), 0.0);
  // No replayed people: not applicable (NaN, written as null), never a silent zero.
  auto plain = f.run(scenario_yaml("  people:\n    - {start: [3, 3]}\n"));
  EXPECT_TRUE(std::isnan(metric(plain.log, "replay_drift_mean")));
  EXPECT_TRUE(std::isnan(metric(plain.log, "replay_drift_max")));
  EXPECT_TRUE(std::isnan(metric(plain.log, "replay_switched")));
}

TEST(ReplayReact, TimeToCollisionSwitchFiresBeforeTheDistanceSwitchHeadOn) {
  Folder f("ttc");
  // Walks +x at 1 m/s from x = -6 for 16 s, toward a robot that drives -x toward its goal.
  f.write("tracks.txt", eth_ucy_text({{1, 0, 400, [](double t) { return Vec2(-6.0 + t, 0.0); }}}));
  auto run = [&](const std::string& extra) {
    return f.run(scenario_yaml(one_person(extra), "[6, 0, 3.14159265]", "[-6, 0]", 14),
                 "goal-straight");
  };
  auto by_distance = run(", switch_distance: 1.5");
  auto by_ttc = run(", switch_ttc: 2.0");
  const int kd = switch_step(by_distance.log, 0), kt = switch_step(by_ttc.log, 0);
  ASSERT_GT(kd, 0);
  ASSERT_GT(kt, 0);
  EXPECT_LT(kt, kd) << "TTC fires first";
  auto gap = [](const sim::EpisodeLog& log, int k) {
    return dist(log.steps[k - 1].people[0].position, log.steps[k - 1].robot.pose.position());
  };
  EXPECT_LT(gap(by_distance.log, kd), 1.5);
  EXPECT_GT(gap(by_ttc.log, kt), 2.5) << "2 s at a closing speed of 1-2 m/s plus the radii";
  // Either trigger switches: with both keys the earlier one wins.
  auto both = run(", switch_distance: 1.5, switch_ttc: 2.0");
  EXPECT_EQ(switch_step(both.log, 0), kt);
}

TEST(ReplayReact, TimeToCollisionIgnoresARobotBesideThePath) {
  Folder f("beside");
  f.write("tracks.txt", eth_ucy_text({walker()}));
  // The robot stands 2 m beside the path: never on a collision course, but within 2.5 m.
  auto ttc = f.run(scenario_yaml(one_person(", switch_ttc: 5.0"), "[0, 2, 0]", "[0.5, 2]", 14));
  EXPECT_EQ(switch_step(ttc.log, 0), -1);
  EXPECT_EQ(metric(ttc.log, "replay_drift_max"), 0.0);
  auto near =
      f.run(scenario_yaml(one_person(", switch_distance: 2.5"), "[0, 2, 0]", "[0.5, 2]", 14));
  EXPECT_GT(switch_step(near.log, 0), 0);
}

// Three ids with their own schedules: 4 in frames 0..100 (0-4 s), 7 in 50..200 (2-8 s), 9 in
// 120..160 (4.8-6.4 s).
std::vector<Track> three_tracks() {
  return {{7, 50, 200, [](double t) { return Vec2(t, 1.0); }},
          {4, 0, 100, [](double t) { return Vec2(-t, -1.0); }},
          {9, 120, 160, [](double t) { return Vec2(5.0, t - 5.0); }}};
}

std::string spawn(const std::string& extra) {
  return "  model: sfm\n  spawns:\n    - {type: replay, file: crowd.txt, frame_period: 0.04" +
         extra + "}\n";
}

TEST(ReplayReact, WholeFileSpawnMakesOnePersonPerIdOnItsSchedule) {
  Folder f("spawn");
  const auto tracks = three_tracks();
  f.write("crowd.txt", eth_ucy_text(tracks));
  auto r = f.run(scenario_yaml(spawn(""), "[-15, -15, 0]", "[-14, -15]", 9));
  ASSERT_EQ(r.log.attributes.size(), 3u);
  // In id order: 4, 7, 9.
  const Track* by_person[3] = {&tracks[1], &tracks[0], &tracks[2]};
  for (const auto& s : r.log.steps) {
    for (int k = 0; k < 3; ++k) {
      const Track& tr = *by_person[k];
      const double first = tr.first_frame * kFramePeriod, last = tr.last_frame * kFramePeriod;
      if (std::abs(s.t - first) < 1e-6 || std::abs(s.t - last) < 1e-6) continue;  // the edges
      const bool present = s.t > first && s.t < last;
      EXPECT_EQ(s.people[k].active, present) << "id " << tr.id << " t=" << s.t;
      if (present) {
        EXPECT_LT(dist(s.people[k].position, tr.at(s.t)), 1e-3) << "id " << tr.id << " t=" << s.t;
        ASSERT_NE(recorded(s, k), nullptr);
      }
    }
  }
  EXPECT_EQ(metric(r.log, "replay_drift_max"), 0.0);

  // `ids` picks some, in the listed order; start_time shifts the whole recording.
  auto some = f.scenario(scenario_yaml(spawn(", ids: [9, 4], start_time: 50")));
  agents::Crowd crowd(some, 0);
  ASSERT_EQ(crowd.initial_people().size(), 2u);
  EXPECT_FALSE(crowd.initial_people()[0].active) << "id 9 appears at frame 120";
  EXPECT_TRUE(crowd.initial_people()[1].active) << "id 4 is under way at frame 50";
  EXPECT_LT(dist(crowd.initial_people()[1].position, tracks[1].at(2.0)), 1e-9);
}

// Throws InputError at (file, line, column) with `needle` in its message.
void expect_input_error(const std::function<void()>& f, const std::string& file_suffix, int line,
                        int column, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected an error about " << needle;
  } catch (const InputError& e) {
    const std::string& file = e.where().file;
    EXPECT_TRUE(file.size() >= file_suffix.size() &&
                file.compare(file.size() - file_suffix.size(), file_suffix.size(), file_suffix) ==
                    0)
        << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, column) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// 1-based column of `token` in line `line` (1-based) of `text`.
int column_of(const std::string& text, int line, const std::string& token) {
  std::istringstream in(text);
  std::string l;
  for (int i = 0; i < line; ++i) std::getline(in, l);
  return static_cast<int>(l.find(token)) + 1;
}

TEST(ReplayReact, BrokenInputsNameFileLineAndColumn) {
  Folder f("broken");
  f.write("crowd.txt", eth_ucy_text(three_tracks()));
  auto build = [&](const std::string& yaml) {
    return [&f, yaml] { agents::Crowd crowd(f.scenario(yaml), 0); };
  };
  constexpr int kSpawnLine = 10;  // scenario_yaml: "crowd:" on line 8, model 9, spawns 10 ...
  const std::string negative = scenario_yaml(spawn(", switch_ttc: -1"));
  expect_input_error(build(negative), "s.yaml", kSpawnLine + 1,
                     column_of(negative, kSpawnLine + 1, "-1"), "switch_ttc");
  const std::string unknown = scenario_yaml(spawn(", ids: [4, 99]"));
  expect_input_error(build(unknown), "s.yaml", kSpawnLine + 1,
                     column_of(unknown, kSpawnLine + 1, "99"), "no track with id 99");
  const std::string twice = scenario_yaml(spawn(", ids: [4, 7, 4]"));
  expect_input_error(build(twice), "s.yaml", kSpawnLine + 1, column_of(twice, kSpawnLine + 1, "4]"),
                     "listed twice");
  const std::string typo = scenario_yaml(spawn(", switch_dist: 2"));
  expect_input_error(build(typo), "s.yaml", kSpawnLine + 1, column_of(typo, kSpawnLine + 1, "2}"),
                     "switch_dist");
  // The same negative value on the single-person behaviour.
  f.write("tracks.txt", eth_ucy_text({walker()}));
  const std::string single = scenario_yaml(one_person(", switch_ttc: -0.5"));
  expect_input_error(build(single), "s.yaml", 11, column_of(single, 11, "-0.5"), "switch_ttc");
  // ETH's obsmat.txt-like rows with velocities (6 columns) are not the 4-column layout.
  f.write("six.txt", "780\t1\t8.457\t3.588\t1.672\t0.176\n786\t1\t9.126\t3.659\t1.663\t0.327\n");
  const std::string six = "  spawns:\n    - {type: replay, file: six.txt, frame_period: 0.0667}\n";
  expect_input_error(build(scenario_yaml(six)), "six.txt", 1,
                     static_cast<int>(std::string("780\t1\t8.457\t3.588\t").size()) + 1,
                     "expected 4 fields");
}

TEST(ReplayReact, ValidateExitsTwoWithTheLocation) {
  const std::string bin = std::string(SOCNAV_BINARY_DIR) + "/socnav";
  ASSERT_TRUE(fs::exists(bin)) << bin << " not built: build the socnav target before test_crowd";
  Folder f("cli");
  f.write("crowd.txt", eth_ucy_text(three_tracks()));
  const std::string yaml = f.write("bad.yaml", scenario_yaml(spawn(", switch_ttc: -1")));
  const std::string out = (f.dir / "out.txt").string();
  int rc = std::system((bin + " scenarios validate " + yaml + " > " + out + " 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(yaml + ":11:"), std::string::npos) << text;
}

}  // namespace
}  // namespace socnav
