// vary: expansion (grids, random samples, suite-level axes), key-path overrides, suites.
#include "scenarios/vary.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "scenarios/suite.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;

Value yaml(const std::string& text) { return parse_yaml(text, "vary.yaml"); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Grouped into few tests (few processes under ctest); each case is a SCOPED_TRACE.
TEST(Vary, Expansion) {
  {
    SCOPED_TRACE("NothingToVaryGivesOneEmptyVariation");
    auto v = expand_vary(Value{}, Value{});
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(v[0].label, "");
    EXPECT_TRUE(v[0].overrides.map.empty());
  }
  {
    SCOPED_TRACE("GridIsCartesianProductLastAxisFastest");
    auto v = expand_vary(yaml("robot.max_speed: [0.5, 1.0]\ncrowd.model: [sfm, orca, simple]\n"),
                         Value{});
    ASSERT_EQ(v.size(), 6u);
    EXPECT_EQ(v[0].label, "robot.max_speed=0.5,crowd.model=sfm");
    EXPECT_EQ(v[1].label, "robot.max_speed=0.5,crowd.model=orca");
    EXPECT_EQ(v[3].label, "robot.max_speed=1.0,crowd.model=sfm");
    EXPECT_EQ(v[5].label, "robot.max_speed=1.0,crowd.model=simple");
    ASSERT_EQ(v[5].overrides.map.size(), 2u);
    EXPECT_EQ(v[5].overrides.map[0].first, "robot.max_speed");
    EXPECT_EQ(v[5].overrides.map[1].second.scalar, "simple");
  }
  {
    SCOPED_TRACE("RandomSamplesAreSeededInRangeAndIndependentPerAxis");
    auto a =
        expand_vary(yaml("robot.max_speed: {uniform: [0.5, 1.5]}\nsamples: 5\nseed: 3\n"), Value{});
    auto b =
        expand_vary(yaml("robot.max_speed: {uniform: [0.5, 1.5]}\nsamples: 5\nseed: 3\n"), Value{});
    auto c =
        expand_vary(yaml("robot.max_speed: {uniform: [0.5, 1.5]}\nsamples: 5\nseed: 4\n"), Value{});
    // Adding another random axis does not change the draws of the first.
    auto d = expand_vary(yaml("robot.max_speed: {uniform: [0.5, 1.5]}\n"
                              "robot.radius: {choice: [0.2, 0.3]}\nsamples: 5\nseed: 3\n"),
                         Value{});
    ASSERT_EQ(a.size(), 5u);
    ASSERT_EQ(d.size(), 5u);
    bool differs = false;
    for (size_t i = 0; i < 5; ++i) {
      double x = a[i].overrides.map[0].second.as_number();
      EXPECT_GE(x, 0.5);
      EXPECT_LE(x, 1.5);
      EXPECT_EQ(a[i].label, b[i].label);
      EXPECT_EQ(a[i].overrides.map[0].second.scalar, d[i].overrides.map[0].second.scalar);
      differs = differs || a[i].label != c[i].label;
      EXPECT_NE(a[i].label.find("sample=" + std::to_string(i)), std::string::npos);
    }
    EXPECT_TRUE(differs) << "another seed must give other draws";
    EXPECT_EQ(a[0].label, "robot.max_speed=" + a[0].overrides.map[0].second.scalar + ",sample=0");
  }
  {
    SCOPED_TRACE("GridTimesSamplesAndOtherDistributions");
    auto v = expand_vary(
        yaml("robot.max_speed: [0.5, 1.0]\n"
             "crowd.attributes.preferred_speed: {normal: [1.2, 0.5], clip: [1.0, 1.3]}\n"
             "robot.goal_radius: {integer: [1, 3]}\nsamples: 3\n"),
        Value{});
    ASSERT_EQ(v.size(), 6u);
    for (const auto& x : v) {
      double s = x.overrides.map[1].second.as_number();
      EXPECT_GE(s, 1.0);
      EXPECT_LE(s, 1.3);
      double r = x.overrides.map[2].second.as_number();
      EXPECT_TRUE(r == 1 || r == 2 || r == 3);
    }
    EXPECT_EQ(v[2].overrides.map[0].second.scalar, "0.5");
    EXPECT_EQ(v[3].overrides.map[0].second.scalar, "1.0");
  }
  {
    SCOPED_TRACE("UniformPointDrawsInsideTheBox");
    auto v = expand_vary(yaml("crowd.people[0].start: {uniform: [[1, -2], [3, -1]]}\nsamples: 4\n"),
                         Value{});
    ASSERT_EQ(v.size(), 4u);
    for (const auto& x : v) {
      sim::Vec2 p = x.overrides.map[0].second.as_point();
      EXPECT_GE(p.x(), 1);
      EXPECT_LE(p.x(), 3);
      EXPECT_GE(p.y(), -2);
      EXPECT_LE(p.y(), -1);
    }
    EXPECT_NE(v[0].label.find("crowd.people[0].start=["), std::string::npos) << v[0].label;
  }
  {
    SCOPED_TRACE("SuiteAxesReplaceScenarioAxesOfTheSameKey");
    auto v = expand_vary(yaml("robot.max_speed: [0.5, 1.0]\nrobot.radius: [0.2, 0.3]\n"),
                         yaml("robot.max_speed: [2.0]\ntime_limit: [10, 20]\n"));
    ASSERT_EQ(v.size(), 4u);
    EXPECT_EQ(v[0].label, "robot.max_speed=2.0,robot.radius=0.2,time_limit=10");
    EXPECT_EQ(v[3].label, "robot.max_speed=2.0,robot.radius=0.3,time_limit=20");
  }
}

TEST(Vary, MalformedBlocksAreRejected) {
  {
    SCOPED_TRACE("MalformedBlocksAreRejected");
    EXPECT_NE(error_of([] {
                expand_vary(yaml("robot.max_speed: {uniform: [0.5, 1.5]}\n"), Value{});
              }).find("vary.yaml:1:18: robot.max_speed: vary: a random axis needs 'samples: N'"),
              std::string::npos);
    EXPECT_NE(
        error_of([] {
          expand_vary(yaml("robot.max_speed: 0.5\n"), Value{});
        }).find("vary.yaml:1:18: robot.max_speed: expected a list of values or a distribution"),
        std::string::npos);
    EXPECT_NE(error_of([] {
                expand_vary(yaml("robot.max_speed: []\n"), Value{});
              }).find("robot.max_speed: expected at least one value"),
              std::string::npos);
    EXPECT_NE(error_of([] {
                expand_vary(yaml("x: {uniform: [2, 1]}\nsamples: 2\n"), Value{});
              }).find("vary.yaml:1:14: x.uniform: expected [lo, hi] with lo <= hi"),
              std::string::npos);
    EXPECT_NE(
        error_of([] {
          expand_vary(yaml("crowd.people[x].start: [[1, 2]]\n"), Value{});
        }).find("vary: bad key path 'crowd.people[x].start': list index must be a whole number"),
        std::string::npos);
    EXPECT_NE(error_of([] {
                expand_vary(yaml("extends: [a.yaml]\n"), Value{});
              }).find("'extends' cannot be varied"),
              std::string::npos);
  }
}

TEST(Vary, SetPathReachesIntoListsWithoutReplacingThem) {
  {
    SCOPED_TRACE("SetPathReachesIntoListsWithoutReplacingThem");
    Value doc = yaml(
        "crowd:\n  people:\n    - {start: [1, 2]}\n    - {start: [3, 4], attributes: {shirt: "
        "red}}\n");
    Value speed = yaml("1.7");
    set_path(doc, "crowd.people[1].attributes.preferred_speed", speed);
    set_path(doc, "robot.max_speed", yaml("0.8"));  // missing parent maps are created
    const Value& people = *doc.find("crowd")->find("people");
    ASSERT_EQ(people.list.size(), 2u);
    EXPECT_EQ(people.list[0].find("start")->list[0].scalar, "1");
    const Value& attrs = *people.list[1].find("attributes");
    EXPECT_EQ(attrs.find("shirt")->scalar, "red");
    EXPECT_EQ(attrs.find("preferred_speed")->scalar, "1.7");
    EXPECT_EQ(attrs.find("preferred_speed")->path, "crowd.people[1].attributes.preferred_speed");
    EXPECT_EQ(doc.find("robot")->find("max_speed")->scalar, "0.8");

    EXPECT_NE(error_of([&] {
                set_path(doc, "crowd.people[2].start", speed);
              }).find("vary: 'crowd.people[2].start': 'crowd.people' has 2 items, no index 2"),
              std::string::npos);
    EXPECT_NE(error_of([&] {
                set_path(doc, "crowd.people.start", speed);
              }).find("'crowd.people' is a list, not a map"),
              std::string::npos);
  }
}

// A suite with a vary grid over two scenarios on disk: order, labels and materialise().
class SuiteFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("socnav_vary_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write("a.yaml",
          std::string(kScenario) +
              "name: a\nvary:\n  crowd.people[0].attributes.preferred_speed: [0.6, 0.9]\n");
    write("b.yaml", std::string(kScenario) + "name: b\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  // Writes the suite file s.yaml and returns its path.
  std::string suite_file(const std::string& text) {
    write("s.yaml", text);
    return (dir_ / "s.yaml").string();
  }
  static constexpr const char* kScenario =
      "format: socnav/scenario@1\n"
      "robot: {start: [0, 0, 0], goal: [5, 0]}\n"
      "crowd:\n"
      "  people:\n"
      "    - {start: [3, 1], behaviour: {type: waypoints, waypoints: [[0, 1]]}}\n"
      "    - {start: [3, -1]}\n";
  fs::path dir_;
};

TEST_F(SuiteFiles, ExpandsScenarioAndSuiteVaryInOrder) {
  const std::string path = suite_file(
      "format: socnav/suite@1\nname: s\nscenarios: [a.yaml, b.yaml]\nseeds: [4, 5]\n"
      "policies: [goal-straight]\nvary:\n  robot.max_speed: [0.5, 1.5]\n");
  Suite suite = load_suite(path);
  // a: 2 (own) x 2 (suite) variations, b: 2 (suite); times 2 seeds.
  ASSERT_EQ(suite.episodes.size(), 12u);
  EXPECT_EQ(suite.episodes[0].variation,
            "crowd.people[0].attributes.preferred_speed=0.6,robot.max_speed=0.5");
  EXPECT_EQ(suite.episodes[0].seed, 4u);
  EXPECT_EQ(suite.episodes[1].seed, 5u);
  EXPECT_EQ(suite.episodes[2].variation,
            "crowd.people[0].attributes.preferred_speed=0.6,robot.max_speed=1.5");
  EXPECT_EQ(suite.episodes[8].scenario_name, "b");
  EXPECT_EQ(suite.episodes[8].variation, "robot.max_speed=0.5");

  Scenario s = materialise(suite.episodes[2]);
  EXPECT_DOUBLE_EQ(s.robot.max_speed, 1.5);
  ASSERT_EQ(s.crowd.people.size(), 2u);
  EXPECT_EQ(s.crowd.people[0].attributes.find("preferred_speed")->scalar, "0.6");
  EXPECT_EQ(s.crowd.people[0].behaviour.type, "waypoints");  // the rest of the person is kept
  EXPECT_EQ(s.crowd.people[1].start, sim::Vec2(3, -1));

  // Keys are unique, config hashes differ between variations and repeat on reload.
  Suite again = load_suite(path);
  std::set<std::string> keys;
  for (size_t i = 0; i < suite.episodes.size(); ++i) {
    keys.insert(suite.episodes[i].key());
    EXPECT_EQ(suite.episodes[i].key(), again.episodes[i].key());
    EXPECT_EQ(config_hash(suite.episodes[i], materialise(suite.episodes[i])),
              config_hash(again.episodes[i], materialise(again.episodes[i])));
  }
  EXPECT_EQ(keys.size(), suite.episodes.size());
  EXPECT_NE(config_hash(suite.episodes[0], materialise(suite.episodes[0])),
            config_hash(suite.episodes[2], materialise(suite.episodes[2])));
}

// The episodes of one variation (its seeds and policies) share one copy of its overrides, so a
// suite of many variations x many seeds does not copy each variation per episode.
TEST_F(SuiteFiles, EpisodesOfOneVariationShareItsOverrides) {
  Suite suite = load_suite(suite_file(
      "format: socnav/suite@1\nname: s\nscenarios: [b.yaml]\nseeds: 3\n"
      "policies: [goal-straight, stop]\nvary:\n  robot.max_speed: [0.5, 1.5]\n"));
  ASSERT_EQ(suite.episodes.size(), 12u);
  for (size_t i = 1; i < 6; ++i)
    EXPECT_EQ(suite.episodes[i].overrides, suite.episodes[0].overrides);
  EXPECT_NE(suite.episodes[6].overrides, suite.episodes[0].overrides);
  EXPECT_EQ(suite.episodes[6].override_values().map.at(0).second.scalar, "1.5");
  // An episode made by hand has no overrides and materialises the file as it is.
  EpisodeSpec plain;
  plain.scenario_file = (dir_ / "b.yaml").string();
  EXPECT_TRUE(plain.override_values().is_null());
  EXPECT_DOUBLE_EQ(materialise(plain).robot.max_speed,
                   load_scenario(plain.scenario_file).robot.max_speed);
}

// A 100-byte vary block must not make `validate` or `sweep` spend minutes and gigabytes
// validating variations: more than kMaxVariations is one located error, before any is built.
TEST_F(SuiteFiles, TooManyVariationsAreRefusedAtTheVaryBlock) {
  std::string speeds, radii;
  for (int i = 0; i < 1000; ++i) speeds += (i ? ", " : "") + std::to_string(0.5 + i * 0.001);
  for (int i = 0; i < 101; ++i) radii += (i ? ", " : "") + std::to_string(0.2 + i * 0.001);
  const std::string path =
      suite_file("format: socnav/suite@1\nname: s\nscenarios: [b.yaml]\npolicies: [stop]\n"
                 "vary:\n  robot.max_speed: [" + speeds + "]\n  robot.goal_radius: [" + radii +
                 "]\n");
  const std::string e = error_of([&] { load_suite(path); });
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_NE(e.find("s.yaml:6:3: vary: more than 100000 variations"), std::string::npos) << e;
}

TEST_F(SuiteFiles, BadVariationIsRejectedAtSuiteLoad) {
  write("s.yaml",
        "format: socnav/suite@1\nname: s\nscenarios: [b.yaml]\npolicies: [stop]\n"
        "vary:\n  robot.max_speed: [0.5, -1]\n");
  std::string e = error_of([&] { load_suite((dir_ / "s.yaml").string()); });
  EXPECT_NE(e.find("s.yaml:6:26: robot.max_speed: expected a number in [0.01, 5], got -1"),
            std::string::npos)
      << e;
  write("t.yaml",
        "format: socnav/suite@1\nname: t\nscenarios: [b.yaml]\npolicies: [stop]\n"
        "vary:\n  crowd.people[7].start: [[1, 1]]\n");
  e = error_of([&] { load_suite((dir_ / "t.yaml").string()); });
  EXPECT_NE(e.find("'crowd.people' has 2 items, no index 7"), std::string::npos) << e;
}

}  // namespace
}  // namespace socnav::scenarios
