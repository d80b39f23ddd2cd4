// Rescoring trajectories (`socnav score`): socnav's own files give back the run's metrics exactly
// under every profile; a foreign file with the minimal columns gets derived velocities, headings
// and events; broken files are InputErrors at FILE:LINE:COL.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "common/input_error.h"
#include "common/outside_file.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "sim/trajectory_file.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(Rescore, SocnavFilesGiveTheRunsMetricsExactlyUnderEveryProfile) {
  for (const char* name : {"frontal_approach", "leave_group", "perpendicular_traffic"}) {
    auto s = scenarios::load_scenario(std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/" +
                                      name + ".yaml");
    sim::RunOptions o;
    o.policy = "goal-straight";
    o.seed = 2;
    o.max_time = 15;
    sim::EpisodeResult result = sim::run_episode(s, o);
    eval::MetricValues none;
    std::string json = sim::episode_summary(s, o, result, none).dump();
    sim::EpisodeLog log = sim::parse_trajectory_csv(sim::trajectory_csv(result.log), "t.csv");
    sim::EpisodeFacts facts = sim::episode_facts_from_json(json, "episode.json");
    ASSERT_TRUE(facts.events.has_value());
    sim::apply_facts(log, facts);
    EXPECT_EQ(log.steps.size(), result.log.steps.size());
    for (const auto& profile : eval::metric_profile_names()) {
      eval::MetricValues want = eval::compute_metrics(result.log, sim::episode_info(s), profile);
      eval::MetricValues got = eval::compute_metrics(log, facts.info, profile);
      ASSERT_EQ(want.size(), got.size());
      for (size_t i = 0; i < want.size(); ++i)
        EXPECT_TRUE(same(want[i].second, got[i].second))
            << name << " " << profile << " " << want[i].first << ": " << want[i].second << " vs "
            << got[i].second;
    }
  }
}

TEST(Rescore, MinimalForeignLayoutDerivesMotionAndEvents) {
  // The robot drives +x at 1 m/s; person 0 appears at the third row, standing at x = 0.8; the
  // robot's disc (0.3) touches theirs (0.25 default) when x > 0.25.
  std::string csv =
      "t,robot_x,robot_y,p0_x,p0_y\n"
      "0.0,0.0,0,,\n"
      "0.1,0.1,0,,\n"
      "0.2,0.2,0,0.8,0\n"
      "0.3,0.3,0,0.8,0\n";
  sim::EpisodeLog log = sim::parse_trajectory_csv(csv, "foreign.csv");
  ASSERT_EQ(log.steps.size(), 4u);
  EXPECT_DOUBLE_EQ(log.dt, 0.1);
  EXPECT_NEAR(log.steps[2].robot.v, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(log.steps[2].robot.pose.theta, 0.0);
  EXPECT_FALSE(log.steps[1].people[0].active);
  EXPECT_TRUE(log.steps[2].people[0].active);
  EXPECT_DOUBLE_EQ(log.attributes[0].radius, 0.25);
  EXPECT_EQ(log.steps[3].people[0].velocity.norm(), 0.0);  // standing
  eval::EpisodeInfo info;
  info.robot_radius = 0.3;
  info.goal = {5, 0};
  sim::derive_events(log, info);
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_EQ(log.events[0].kind, sim::EventKind::kCollisionPerson);
  EXPECT_DOUBLE_EQ(log.events[0].t, 0.3);
  EXPECT_TRUE(log.events[0].robot_at_fault);
  EXPECT_EQ(log.outcome, sim::Outcome::kCollision);
}

// FILE:LINE:COL and the message of parsing `csv`.
std::string error_of(const std::string& csv) {
  try {
    sim::parse_trajectory_csv(csv, "bad.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Rescore, BrokenTrajectoriesAreLocatedErrors) {
  const std::string head = "t,robot_x,robot_y,p0_x,p0_y\n";
  EXPECT_EQ(error_of(""), "bad.csv:1:1: empty file: expected a header line");
  EXPECT_EQ(error_of(head), "bad.csv:2:1: no rows after the header");
  EXPECT_EQ(error_of("t,robot_y\n0.1,0\n"), "bad.csv:1:1: missing column 'robot_x'");
  EXPECT_EQ(error_of("t,robot_x,robot_y,robot_x\n"),
            "bad.csv:1:19: column 'robot_x' appears twice");
  EXPECT_EQ(error_of("t,robot_x,robot_y,p3_x\n"), "bad.csv:1:1: person p3 has no column 'p3_y'");
  EXPECT_EQ(error_of(head + "0.1,0,0,1\n"),
            "bad.csv:2:10: expected 5 fields as in the header, got 4");
  EXPECT_EQ(error_of(head + "0.1,zero,0,1,1\n"),
            "bad.csv:2:5: expected a finite number for robot_x, got 'zero'");
  EXPECT_EQ(error_of(head + "0.1,0,nan,1,1\n"),
            "bad.csv:2:7: expected a finite number for robot_y, got 'nan'");
  EXPECT_EQ(error_of(head + "0.1,1e300,0,1,1\n"), "bad.csv:2:5: robot_x out of range");
  EXPECT_EQ(error_of(head + "0.2,0,0,1,1\n0.1,0,0,1,1\n"), "bad.csv:3:1: t does not increase");
  EXPECT_NE(error_of(head + "0.1,0,0,1,1\n0.2,0,0,1,1\n0.5,0,0,1,1\n")
                .find("bad.csv:3:1: rows must be evenly spaced in t"),
            std::string::npos);
  EXPECT_EQ(error_of("t,robot_x,robot_y,p0_x,p0_y,p0_active\n0.1,0,0,1,1,2\n"),
            "bad.csv:2:13: p0_active must be 0 or 1");
  EXPECT_EQ(error_of("t,robot_x,robot_y,p0_x,p0_y,p0_radius\n0.1,0,0,1,1,0\n"),
            "bad.csv:2:13: p0_radius must be > 0");
  EXPECT_EQ(error_of("t,robot_x,robot_y,p0_x,p0_y,p0_group\n0.1,0,0,1,1,0.5\n"),
            "bad.csv:2:13: p0_group must be a whole number >= -1");
}

std::string json_error_of(const std::string& json) {
  try {
    sim::episode_facts_from_json(json, "e.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Rescore, BrokenEpisodeJsonIsNamedByKey) {
  EXPECT_EQ(json_error_of("{\"robot\": [1,\n 2"), "e.json:2:3: malformed JSON");
  EXPECT_NE(json_error_of("{}").find("e.json: 'robot': expected an object"), std::string::npos);
  const std::string robot = R"("robot": {"radius": 0.3, "start": [0, 0, 0], "goal": [1, 2],
      "goal_radius": 0.3, "max_speed": 1})";
  EXPECT_EQ(json_error_of("{" + robot + "}"), "no error");
  EXPECT_EQ(json_error_of(R"({"robot": {"radius": "big"}})"),
            "e.json: 'robot.start': expected to be present");
  EXPECT_EQ(json_error_of("{" + robot + R"(, "walls": [[0, 0, 1]]})"),
            "e.json: 'walls[]': expected an array of 4 numbers");
  EXPECT_EQ(json_error_of("{" + robot + R"(, "outcome": "won", "events": []})"),
            "e.json: 'outcome': expected success, collision, timeout or running");
  EXPECT_EQ(json_error_of("{" + robot + R"(, "outcome": "success", "events": [{"t": 1,
      "kind": "boom"}]})"),
            "e.json: 'events[].kind': expected collision_person, collision_wall, goal_reached or "
            "timeout");
}

TEST(Rescore, OutsideFilesMustBeRegularAndBounded) {
  const fs::path dir = fs::path(::testing::TempDir()) / "socnav_rescore";
  fs::create_directories(dir);
  auto error_of_path = [](const std::string& path, std::uintmax_t cap) -> std::string {
    try {
      read_outside_file(path, cap);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string fifo = (dir / "fifo").string();
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of_path(fifo, 100), fifo + ": is not a regular file (a FIFO, socket or device?)");
  EXPECT_EQ(error_of_path("/dev/zero", 100),
            "/dev/zero: is not a regular file (a FIFO, socket or device?)");
  EXPECT_EQ(error_of_path(dir.string(), 100), dir.string() + ": is a folder, expected a file");
  const std::string big = (dir / "big.csv").string();
  std::ofstream(big) << std::string(101, 'x');
  EXPECT_EQ(error_of_path(big, 100), big + ": is 101 bytes, more than the 100 this reader accepts");
  EXPECT_NE(error_of_path((dir / "missing").string(), 100).find("cannot open"), std::string::npos);
  // Through the CLI: exit 2, one line.
  const std::string cmd = std::string(SOCNAV_BINARY_DIR) + "/socnav score " + fifo + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  int status = ::pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav
