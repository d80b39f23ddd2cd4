// Strict validation: one test per rule, each with an inline bad scenario and the exact message
// (FILE:LINE:COL: key.path: what was expected).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "scenarios/scenario.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;

// A valid scenario: a 10 x 4 m room with a 1 m door in the wall x = 5.
const std::string kHeader =
    "format: socnav/scenario@1\n"
    "name: test\n"
    "map:\n"
    "  walls:\n"
    "    - [[0, 0], [10, 0], [10, 4], [0, 4], [0, 0]]\n"
    "    - [[5, 0], [5, 1.5]]\n"
    "    - [[5, 2.5], [5, 4]]\n";  // lines 1-7

std::string error_of(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_ERROR(yaml, message)                                  \
  do {                                                               \
    std::string e_ = error_of(yaml);                                 \
    EXPECT_NE(e_.find(message), std::string::npos) << "got: " << e_; \
  } while (0)

// The robot line and the start of a people list: YAML lines 8-10 after kHeader.
const std::string kRobot = "robot: {start: [1, 1, 0], goal: [9, 3]}\ncrowd:\n  people:\n";

// The rules are grouped into a few tests so the suite starts few processes under ctest; each
// rule is its own SCOPED_TRACE case with an inline bad file and the exact expected message.
TEST(Validation, DocumentStructureAndTypes) {
  {
    SCOPED_TRACE("ValidBaseLoads");
    Scenario s =
        load_scenario_text(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\n", "ok.yaml");
    EXPECT_EQ(s.name, "test");
    EXPECT_EQ(s.map.walls.size(), 6u);
  }
  {
    SCOPED_TRACE("MalformedYaml");
    EXPECT_ERROR("format: socnav/scenario@1\nname: [oops\n", "bad.yaml:3:1: malformed YAML");
  }
  {
    SCOPED_TRACE("UnknownTopLevelKey");
    EXPECT_ERROR(
        kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\ntime_limt: 20\n",
        "bad.yaml:9:12: time_limt: unknown key 'time_limt' (expected one of: format, name,");
  }
  {
    SCOPED_TRACE("UnknownNestedKey");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3], max_sped: 2}\n",
                 "bad.yaml:8:51: robot.max_sped: unknown key 'max_sped'");
    EXPECT_ERROR(kHeader + "robot:\n  start: [1, 1, 0]\n  goal: [9, 3]\n  camera: {fov: 1}\n",
                 "bad.yaml:11:17: robot.camera.fov: unknown key 'fov'");
  }
  {
    SCOPED_TRACE("WrongType");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3], max_speed: fast}\n",
                 "bad.yaml:8:52: robot.max_speed: expected a finite number, got 'fast'");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1], goal: [9, 3]}\n",
                 "bad.yaml:8:16: robot.start: expected a pose [x, y, theta]");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\nstop_on_collision: maybe\n",
                 "bad.yaml:9:20: stop_on_collision: expected true or false, got 'maybe'");
  }
  {
    SCOPED_TRACE("MissingRequiredKey");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0]}\n",
                 "bad.yaml:8:8: robot: missing required key 'goal'");
    EXPECT_ERROR("format: socnav/scenario@1\nrobot: {start: [1, 1, 0], goal: [2, 2]}\n",
                 "bad.yaml:1:1: missing required key 'name'");
  }
  {
    SCOPED_TRACE("UnsupportedFormat");
    EXPECT_ERROR("format: socnav/scenario@9\nname: x\n",
                 "bad.yaml:1:9: format: unsupported format 'socnav/scenario@9'");
  }
  {
    SCOPED_TRACE("OutOfRange");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3], radius: -0.3}\n",
                 "bad.yaml:8:49: robot.radius: expected a number in [0.05, 2], got -0.3");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\nphysics_dt: 0\n",
                 "bad.yaml:9:13: physics_dt: expected a number in [0.001, 0.5], got 0");
  }
  {
    SCOPED_TRACE("DecisionPeriodMustBeWholeStepCount");
    EXPECT_ERROR(kHeader +
                     "robot: {start: [1, 1, 0], goal: [9, 3]}\nphysics_dt: 0.05\n"
                     "decision_period: 0.33\n",
                 "bad.yaml:10:18: decision_period: decision_period (0.33 s) must be a whole "
                 "multiple of physics_dt (0.05 s)");
  }
  {
    SCOPED_TRACE("UnknownSurface");
    EXPECT_ERROR(kHeader +
                     "  regions: [{surface: lava, polygon: [[0, 0], [1, 0], [1, 1]]}]\n"
                     "robot: {start: [1, 1, 0], goal: [9, 3]}\n",
                 "bad.yaml:8:23: map.regions[0].surface: unknown surface 'lava'");
  }
  {
    SCOPED_TRACE("UnknownReaction");
    EXPECT_ERROR(kHeader + kRobot + "    - {start: [3, 2], reaction: angry}\n",
                 "bad.yaml:11:33: crowd.people[0].reaction: unknown reaction 'angry' (expected one "
                 "of: regular, impassive, surprised, scared, curious, threatening)");
  }
  {
    SCOPED_TRACE("GroupIndexMustExist");
    EXPECT_ERROR(
        kHeader + kRobot +
            "    - {start: [3, 2], group: 1}\n"
            "  groups: [{formation: conversation, centre: [3, 3]}]\n",
        "bad.yaml:11:30: crowd.people[0].group: group 1 does not exist (crowd.groups has 1)");
  }
  {
    SCOPED_TRACE("PeopleMustBeAList");
    EXPECT_ERROR(
        kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\ncrowd: {people: {start: [1, 1]}}\n",
        "bad.yaml:9:17: crowd.people: expected a list of people");
  }
}

TEST(Validation, RobotStartAndGoal) {
  {
    SCOPED_TRACE("RobotStartInsideWall");
    EXPECT_ERROR(kHeader + "robot: {start: [5.1, 0.5, 0], goal: [9, 3]}\n",
                 "bad.yaml:8:16: robot.start: robot start overlaps a wall or obstacle edge "
                 "(0.10 m from it, radius 0.30 m)");
  }
  {
    SCOPED_TRACE("RobotGoalInsideObstacle");
    EXPECT_ERROR(kHeader +
                     "  obstacles: [[[8, 2], [9.5, 2], [9.5, 3.5], [8, 3.5]]]\n"
                     "robot: {start: [1, 1, 0], goal: [9, 3]}\n",
                 "bad.yaml:9:33: robot.goal: robot goal lies inside an obstacle");
  }
  {
    SCOPED_TRACE("RobotGoalTooCloseToWall");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9.9, 3]}\n",
                 "bad.yaml:8:33: robot.goal: robot goal is closer than the robot radius (0.30 m)");
  }
  {
    SCOPED_TRACE("RobotGoalUnreachable");
    // The door (y in [1.5, 2.5]) is 1 m wide: a robot of radius 0.3 passes, one of 0.6 does not.
    EXPECT_NO_THROW(load_scenario_text(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\n", "x"));
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [8, 2], radius: 0.6}\n",
                 "bad.yaml:8:33: robot.goal: robot goal is unreachable: no collision-free path on "
                 "the static map from robot.start for a robot of radius 0.60 m");
  }
  {
    SCOPED_TRACE("TimeLimitTooShortForShortestPath");
    EXPECT_ERROR(kHeader + "robot: {start: [1, 1, 0], goal: [9, 3]}\ntime_limit: 5\n",
                 "bad.yaml:9:13: time_limit: time_limit 5 s is too short: the shortest path (8.");
  }
}

TEST(Validation, PersonPlacement) {
  {
    SCOPED_TRACE("PersonInsideWall");
    EXPECT_ERROR(kHeader + kRobot + "    - {start: [5, 0.5]}\n",
                 "bad.yaml:11:15: crowd.people[0].start: person 0 overlaps a wall or obstacle edge "
                 "(0.00 m from it, radius 0.25 m)");
  }
  {
    SCOPED_TRACE("PersonInsideObstacle");
    EXPECT_ERROR(kHeader + "  obstacles: [[[2, 2], [3, 2], [3, 3], [2, 3]]]\n" + kRobot +
                     "    - {start: [2.5, 2.5]}\n",
                 "bad.yaml:12:15: crowd.people[0].start: person 0 lies inside an obstacle");
  }
  {
    SCOPED_TRACE("PersonTooCloseToWallForLargestRadius");
    // Radius distribution up to 0.4 m: 0.35 m from the wall is not enough for every seed.
    EXPECT_ERROR(
        kHeader + kRobot + "    - {start: [3, 0.35]}\n  attributes: {radius: [0.2, 0.4]}\n",
        "bad.yaml:11:15: crowd.people[0].start: person 0 overlaps a wall or obstacle edge "
        "(0.35 m from it, radius 0.40 m)");
  }
  {
    SCOPED_TRACE("PeopleOverlapEachOther");
    EXPECT_ERROR(kHeader + kRobot + "    - {start: [3, 2]}\n    - {start: [3.3, 2]}\n",
                 "bad.yaml:12:15: crowd.people[1].start: person 1 overlaps person 0 (0.30 m apart, "
                 "radii 0.25 m + 0.25 m)");
  }
  {
    SCOPED_TRACE("PersonOverlapsRobot");
    EXPECT_ERROR(kHeader + kRobot + "    - {start: [1.4, 1]}\n",
                 "bad.yaml:11:15: crowd.people[0].start: person 0 overlaps the robot start (0.40 m "
                 "apart, radii 0.25 m + 0.30 m)");
  }
}

TEST(Validation, PersonRoutes) {
  {
    SCOPED_TRACE("PersonWaypointUnreachable");
    // A closed box x in [6.5, 8.5], y in [0.5, 2.5]: the waypoint inside it cannot be reached.
    EXPECT_ERROR(
        kHeader + "    - [[6.5, 0.5], [8.5, 0.5], [8.5, 2.5], [6.5, 2.5], [6.5, 0.5]]\n" + kRobot +
            "    - start: [3, 2]\n"
            "      behaviour: {type: waypoints, waypoints: [[4, 3], [7.5, 1.5]]}\n",
        "bad.yaml:13:56: crowd.people[0].behaviour.waypoints[1]: unreachable: no "
        "collision-free path on the static map from crowd.people[0].behaviour.waypoints[0] "
        "for person 0 (radius 0.25 m)");
  }
  {
    SCOPED_TRACE("PersonWaypointInsideWall");
    EXPECT_ERROR(kHeader + kRobot +
                     "    - start: [3, 2]\n"
                     "      behaviour: {type: waypoints, waypoints: [[5, 1]]}\n",
                 "bad.yaml:12:48: crowd.people[0].behaviour.waypoints[0]: person 0 waypoint "
                 "overlaps a wall");
  }
  {
    SCOPED_TRACE("GroupRouteUnreachable");
    EXPECT_ERROR(
        kHeader + "    - [[6.5, 0.5], [8.5, 0.5], [8.5, 2.5], [6.5, 2.5], [6.5, 0.5]]\n" + kRobot +
            "    - {start: [3, 2], group: 0}\n"
            "  groups: [{formation: walk, waypoints: [[7.5, 1.5]]}]\n",
        "bad.yaml:13:42: crowd.groups[0].waypoints[0]: unreachable: no collision-free path "
        "on the static map from crowd.people[0].start");
  }
}

// extends: a child overrides keys of its base; cycles and missing files are errors.
class Extends : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("socnav_extends_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  static std::string error_loading(const std::string& path) {
    try {
      load_scenario(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(Extends, ChildOverridesBaseKeyByKey) {
  write("base.yaml", kHeader +
                         "robot: {start: [1, 1, 0], goal: [9, 3], max_speed: 0.8}\n"
                         "time_limit: 30\ncrowd:\n  people: [{start: [3, 2]}, {start: [3, 3]}]\n");
  std::string child = write("child.yaml",
                            "extends: base.yaml\nname: child\n"
                            "robot: {max_speed: 1.2}\n"
                            "crowd:\n  people: [{start: [7, 2]}]\n");
  Scenario s = load_scenario(child);
  EXPECT_EQ(s.name, "child");
  EXPECT_DOUBLE_EQ(s.robot.max_speed, 1.2);
  EXPECT_EQ(s.robot.goal, sim::Vec2(9, 3));  // kept from the base
  EXPECT_DOUBLE_EQ(s.time_limit, 30);
  ASSERT_EQ(s.crowd.people.size(), 1u);  // lists are replaced, not appended
  EXPECT_EQ(s.crowd.people[0].start, sim::Vec2(7, 2));
  EXPECT_EQ(s.source_file, child);
  // Chains of extends.
  std::string grandchild = write("grandchild.yaml", "extends: child.yaml\ntime_limit: 45\n");
  Scenario g = load_scenario(grandchild);
  EXPECT_EQ(g.name, "child");
  EXPECT_DOUBLE_EQ(g.robot.max_speed, 1.2);
  EXPECT_DOUBLE_EQ(g.time_limit, 45);
}

TEST_F(Extends, ErrorsInTheBaseNameTheBaseFile) {
  write("base.yaml", kHeader + "robot: {start: [1, 1, 0], goal: [9, 3], radius: 9}\n");
  std::string child = write("child.yaml", "extends: base.yaml\nname: child\n");
  std::string e = error_loading(child);
  EXPECT_NE(e.find((dir_ / "base.yaml").string() + ":8:49: robot.radius: expected a number in"),
            std::string::npos)
      << e;
}

TEST_F(Extends, CycleIsAnError) {
  write("a.yaml", "extends: b.yaml\nname: a\n");
  std::string b = write("b.yaml", "extends: a.yaml\nname: b\n");
  std::string e = error_loading(b);
  EXPECT_NE(e.find("a.yaml:1:10: extends: extends: cycle through 'b.yaml'"), std::string::npos)
      << e;
  std::string self = write("self.yaml", "extends: self.yaml\nname: s\n");
  e = error_loading(self);
  EXPECT_NE(e.find("self.yaml:1:10: extends: extends: cycle through 'self.yaml'"),
            std::string::npos)
      << e;
}

TEST_F(Extends, MissingBaseFileIsAnError) {
  std::string child = write("child.yaml", "name: c\nextends: nowhere.yaml\n");
  std::string e = error_loading(child);
  EXPECT_NE(e.find("child.yaml:2:10: extends: extends: no such file '"), std::string::npos) << e;
  EXPECT_NE(e.find("nowhere.yaml'"), std::string::npos) << e;
}

TEST(Resolved, ShowOutputLoadsBackToTheSameScenario) {
  Scenario s = load_scenario_text(
      kHeader +
          "  regions: [{surface: grass, polygon: [[0, 0], [1, 0], [1, 1]]}]\n"
          "robot: {start: [1, 1, 0.3], goal: [9, 3]}\n"
          "crowd:\n  model: {type: sfm, relaxation_time: 0.4}\n"
          "  people: [{start: [3, 2], behaviour: {type: waypoints, waypoints: [[8, 2]]}}]\n"
          "time_limit: 33.3\n",
      "show.yaml");
  Value doc = scenario_to_value(s);
  std::string yaml = to_yaml(doc);
  EXPECT_NE(yaml.find("max_angular_acceleration: 3"), std::string::npos) << yaml;  // a default
  EXPECT_NE(yaml.find("time_limit: 33.3"), std::string::npos) << yaml;
  Scenario again = load_scenario_text(yaml, "again.yaml");
  EXPECT_EQ(to_yaml(scenario_to_value(again)), yaml);
  EXPECT_EQ(again.crowd.model.type, "sfm");
  EXPECT_EQ(again.crowd.model.params.find("relaxation_time")->scalar, "0.4");
}

}  // namespace
}  // namespace socnav::scenarios
