// The shipped scenario library: every file validates (including its crowd and its own vary:
// variations), runs to termination with the goal-straight baseline, loads deterministically;
// the canonical set is complete; suites load; the `socnav scenarios` CLI keeps its contract.
#include "scenarios/library.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "agents/crowd/crowd.h"
#include "scenarios/suite.h"
#include "scenarios/vary.h"
#include "sim/episode.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = std::string(SOCNAV_SOURCE_DIR) + "/scenarios";

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> out;
  for (const char* dir : {"canonical", "sidewalk", "classic"})
    for (const auto& f : find_yaml_files(kRoot + "/" + dir)) out.push_back(f);
  return out;
}

TEST(Library, EveryShippedScenarioValidatesWithItsCrowd) {
  auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 25u + 8u + 2u);
  std::set<std::string> names;
  for (const auto& file : files) {
    SCOPED_TRACE(file);
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(file));
    EXPECT_TRUE(names.insert(s.name).second) << "duplicate name " << s.name;
    EXPECT_EQ(fs::path(file).stem().string(), s.name) << "file name and scenario name differ";
    EXPECT_NE(s.description.find("Purpose:"), std::string::npos);
    EXPECT_NE(s.description.find("Ideal outcome:"), std::string::npos);
    EXPECT_LE(s.time_limit, 60.0);
    for (const auto& v : expand_vary(s.vary, Value{})) {
      Scenario sv = v.overrides.map.empty()
                        ? s
                        : scenario_from_value(apply_overrides(s.resolved, v.overrides));
      try {
        agents::Crowd crowd(sv, 0);
        EXPECT_GE(crowd.initial_people().size(), sv.crowd.people.size());
      } catch (const InputError& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
}

TEST(Library, CanonicalSetIsTheFrancisList) {
  const std::set<std::string> francis = {"frontal_approach",
                                         "pedestrian_obstruction",
                                         "pedestrian_overtaking",
                                         "robot_overtaking",
                                         "down_path",
                                         "intersection_no_gesture",
                                         "intersection_wait",
                                         "intersection_proceed",
                                         "blind_corner",
                                         "narrow_hallway",
                                         "narrow_doorway",
                                         "entering_room",
                                         "exiting_room",
                                         "entering_elevator",
                                         "exiting_elevator",
                                         "join_group",
                                         "leave_group",
                                         "following_human",
                                         "leading_human",
                                         "accompanying_peer",
                                         "crowd_navigation",
                                         "parallel_traffic",
                                         "perpendicular_traffic",
                                         "circular_crossing",
                                         "robot_crowding"};
  std::set<std::string> found;
  for (const auto& f : find_yaml_files(kRoot + "/canonical")) found.insert(load_scenario(f).name);
  EXPECT_EQ(found, francis);
}

TEST(Library, ClassicCrowdNavSetupsMatchCrowdNav) {
  for (const char* name : {"crowdnav_circle_crossing", "crowdnav_square_crossing"}) {
    Scenario s = load_scenario(kRoot + "/classic/" + name + ".yaml");
    EXPECT_EQ(s.crowd.model.type, "orca");
    ASSERT_EQ(s.crowd.people.size(), 5u);
    EXPECT_EQ(s.robot.start.position(), sim::Vec2(0, -4));
    EXPECT_EQ(s.robot.goal, sim::Vec2(0, 4));
    EXPECT_DOUBLE_EQ(s.time_limit, 25);
    for (const auto& p : s.crowd.people) {
      EXPECT_EQ(p.reaction, "impassive");  // CrowdNav's robot is invisible to people
      sim::Vec2 goal = p.behaviour.params.find("waypoints")->list[0].as_point();
      if (std::string(name) == "crowdnav_circle_crossing") {
        EXPECT_NEAR(p.start.norm(), 4.0, 0.71);  // radius 4 plus CrowdNav's +-0.5 m noise
        EXPECT_NEAR((p.start + goal).norm(), 0.0, 1e-9) << "goal is the antipodal point";
      } else {
        EXPECT_LE(std::abs(p.start.x()), 5.0);
        EXPECT_LE(std::abs(p.start.y()), 5.0);
        EXPECT_LT(p.start.x() * goal.x(), 0) << "goal lies in the other half of the square";
      }
    }
  }
}

TEST(Library, EveryShippedScenarioRunsToTerminationWithGoalStraight) {
  for (const auto& file : shipped_scenarios()) {
    SCOPED_TRACE(file);
    Scenario s = load_scenario(file);
    sim::RunOptions options;
    options.policy = "goal-straight";
    options.seed = 1;
    options.max_time = std::min(s.time_limit, 12.0);
    sim::EpisodeResult r;
    try {
      r = sim::run_episode(s, options);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    EXPECT_NE(r.log.outcome, sim::Outcome::kRunning);
    ASSERT_FALSE(r.log.steps.empty());
    EXPECT_LE(r.log.steps.back().t, options.max_time + 1e-6);
    for (const auto& p : r.log.steps.back().people) {
      EXPECT_TRUE(std::isfinite(p.position.x()) && std::isfinite(p.position.y()));
    }
  }
}

TEST(Library, EverySuiteLoads) {
  std::map<std::string, size_t> episodes;
  for (const auto& f : find_yaml_files(kRoot + "/suites")) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(is_suite_file(f));
    Suite suite;
    ASSERT_NO_THROW(suite = load_suite(f));
    episodes[suite.name] = suite.episodes.size();
  }
  EXPECT_EQ(episodes.at("canonical"), 25u * 10u * 6u);  // scenarios x seeds x (esocialnav + 5 baselines)
  EXPECT_EQ(episodes.at("speed_model_grid"), 3u * 3u * 2u * 2u);
  EXPECT_EQ(episodes.at("density_samples"), 4u * 3u * 2u * 2u);
}

TEST(Library, LoadingIsDeterministic) {
  for (const auto& file : shipped_scenarios()) {
    EXPECT_EQ(to_yaml(scenario_to_value(load_scenario(file))),
              to_yaml(scenario_to_value(load_scenario(file))))
        << file;
  }
  Suite a = load_suite(kRoot + "/suites/density_samples.yaml");
  Suite b = load_suite(kRoot + "/suites/density_samples.yaml");
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].key(), b.episodes[i].key());
    EXPECT_EQ(config_hash(a.episodes[i], materialise(a.episodes[i])),
              config_hash(b.episodes[i], materialise(b.episodes[i])));
  }
}

// ---- The CLI contract, through the real binary.

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun socnav(const std::string& args) {
  std::string cmd = std::string(SOCNAV_BINARY_DIR) + "/socnav " + args + " 2>&1";
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(ScenariosCli, ValidateAcceptsTheLibraryAndRejectsBadFiles) {
  CliRun ok = socnav("scenarios validate " + kRoot);
  EXPECT_EQ(ok.code, 0) << ok.out;

  fs::path dir = fs::temp_directory_path() / ("socnav_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad_person.yaml")
      << "format: socnav/scenario@1\nname: b\nrobot: {start: [0, 0, 0], goal: [5, 0]}\n"
         "crowd:\n  people:\n    - {start: [0.2, 0]}\n";
  std::ofstream(dir / "bad_crowd.yaml")
      << "format: socnav/scenario@1\nname: c\nrobot: {start: [0, 0, 0], goal: [5, 0]}\n"
         "crowd:\n  model: {type: sfm, relaxation: 1}\n";
  std::ofstream(dir / "good.yaml")
      << "format: socnav/scenario@1\nname: g\nrobot: {start: [0, 0, 0], goal: [5, 0]}\n";
  CliRun bad = socnav("scenarios validate " + dir.string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find((dir / "bad_person.yaml").string() +
                         ":6:15: crowd.people[0].start: person 0 overlaps the robot start"),
            std::string::npos)
      << bad.out;
  EXPECT_NE(bad.out.find((dir / "bad_crowd.yaml").string() + ":5:"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("3 file(s) checked, 2 invalid"), std::string::npos) << bad.out;
  CliRun good = socnav("scenarios validate " + (dir / "good.yaml").string());
  EXPECT_EQ(good.code, 0) << good.out;
  fs::remove_all(dir);
}

TEST(ScenariosCli, ListAndShow) {
  CliRun list = socnav("scenarios list " + kRoot + "/canonical");
  EXPECT_EQ(list.code, 0) << list.out;
  EXPECT_NE(list.out.find("crowd_navigation"), std::string::npos);
  EXPECT_NE(list.out.find("perpendicular_traffic        0+20"), std::string::npos) << list.out;

  CliRun show = socnav("scenarios show " + kRoot + "/canonical/intersection_wait.yaml");
  ASSERT_EQ(show.code, 0) << show.out;
  // Resolved through extends: the base's walls, the child's person; defaults written out.
  Scenario back = load_scenario_text(show.out, "shown.yaml");
  EXPECT_EQ(back.name, "intersection_wait");
  EXPECT_EQ(back.map.walls.size(),
            load_scenario(kRoot + "/canonical/intersection_no_gesture.yaml").map.walls.size());
  EXPECT_NE(show.out.find("max_angular_acceleration: 3"), std::string::npos);
  EXPECT_EQ(socnav("scenarios show /nonexistent.yaml").code, 2);
}

}  // namespace
}  // namespace socnav::scenarios
